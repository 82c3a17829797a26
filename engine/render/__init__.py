"""The GPU side: everything here talks to moderngl. It reads the frame's queue
(``engine.frame``, plain data the extraction systems write) and never imports a system."""
