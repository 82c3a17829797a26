"""How the batches section is worked out for a view, GL-free: which instances each view
draws (:mod:`.instance_culling`), at which level of detail (:mod:`.detail`), which far ones
nearer ones hide (:mod:`.coverage`), and which pieces draw together (:mod:`.merge`). The
helpers of :class:`engine.systems.batches.BatchSystem` and the views that ask it (shadow
cascades, water reflections), kept out of ``engine/systems``, which holds systems only.
"""
