"""The GPU side. Import submodules explicitly: ``engine.render.queue`` is plain data and is what
systems use; everything else here talks to moderngl."""
