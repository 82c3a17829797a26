"""The old name of :mod:`engine.data_dirs` (where the shipped shaders and assets are), kept
for one release, warning once: it was too close to :mod:`engine.assets.paths`, which checks
the file references inside an asset."""

from engine.deprecation import moved

__getattr__ = moved(
    __name__,
    {"ASSET_DIR": "engine.data_dirs:ASSET_DIR", "SHADER_DIR": "engine.data_dirs:SHADER_DIR"},
)
