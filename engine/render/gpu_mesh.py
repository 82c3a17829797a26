"""Meshes on the GPU: one interleaved vertex buffer and an index buffer per MeshData."""

from __future__ import annotations

import moderngl
import numpy as np

from engine.assets.mesh import MeshData

VERTEX_FORMAT = (("in_position", 3), ("in_normal", 3), ("in_uv", 2), ("in_tangent", 4))
INSTANCE_FORMAT = (("in_model", 16), ("in_atlas_offset", 2))
# Skinned meshes: four palette slots (as floats: exact up to 2^24) and their weights.
SKIN_FORMAT = (("in_joints", 4), ("in_weights", 4))


def buffer_layout(program: moderngl.Program, fields: tuple[tuple[str, int], ...]) -> tuple:
    """A moderngl format string that skips (pads over) attributes the program does not use."""
    tokens, names = [], []
    for name, count in fields:
        if name in program:
            tokens.append(f"{count}f")
            names.append(name)
        else:
            tokens.append(f"{count * 4}x")
    return " ".join(tokens), names


class GpuMesh:
    """A MeshData uploaded once; vertex arrays are made per (program, instance buffer)."""

    def __init__(self, ctx: moderngl.Context, mesh: MeshData) -> None:
        tangents = (
            mesh.tangents if mesh.tangents is not None else np.zeros((len(mesh.positions), 4))
        )
        data = np.hstack([mesh.positions, mesh.normals, mesh.uvs, tangents]).astype(np.float32)
        self.ctx = ctx
        self.vbo = ctx.buffer(np.ascontiguousarray(data).tobytes())
        self.ibo = ctx.buffer(mesh.indices.astype(np.uint32).tobytes())
        self.index_count = len(mesh.indices)
        self.bounds = mesh.bounds()  # (centre, radius) in mesh space, for the LOD cross-fade
        heights = mesh.positions[:, 1] if len(mesh.positions) else np.zeros(1)
        low, high = float(heights.min()), float(heights.max())
        self.heights = (low, max(high - low, 1e-3))  # lowest y and height, for sway
        self.skin = None
        if mesh.joints is not None and mesh.weights is not None:
            skin = np.hstack([mesh.joints, skin_weights(mesh.weights)]).astype(np.float32)
            self.skin = ctx.buffer(np.ascontiguousarray(skin).tobytes())

    def vertex_array(
        self, program: moderngl.Program, instances: moderngl.Buffer | None = None
    ) -> moderngl.VertexArray:
        vertex_fmt, vertex_names = buffer_layout(program, VERTEX_FORMAT)
        content = [(self.vbo, vertex_fmt, *vertex_names)]
        if self.skin is not None and "in_joints" in program:
            skin_fmt, skin_names = buffer_layout(program, SKIN_FORMAT)
            content.append((self.skin, skin_fmt, *skin_names))
        if instances is not None:
            instance_fmt, instance_names = buffer_layout(program, INSTANCE_FORMAT)
            content.append((instances, instance_fmt + "/i", *instance_names))
        return self.ctx.vertex_array(program, content, self.ibo, index_element_size=4)

    def release(self) -> None:
        self.vbo.release()
        self.ibo.release()
        if self.skin is not None:
            self.skin.release()


def skin_weights(weights: np.ndarray) -> np.ndarray:
    """Weights renormalised to sum to 1 per vertex (files round them; the shader sums the
    four matrices as given). Loaders refuse all-zero rows; one left here keeps its zeros."""
    weights = np.asarray(weights, dtype=np.float64)
    total = weights.sum(axis=1, keepdims=True)
    return np.where(total > 0.0, weights / np.where(total > 0.0, total, 1.0), 0.0)


def atlas_offsets(indices: np.ndarray, rows: int) -> np.ndarray:
    """Cell offsets (in cells) of atlas ``indices`` on an N x N atlas, for UVs with v up.

    Index 0 is the top-left cell and indices run along rows, as atlases are drawn; the shader
    maps ``uv`` to ``(uv + offset) / rows``.
    """
    index = np.asarray(indices, dtype=np.int64) % (rows * rows)
    column, row = index % rows, index // rows
    return np.stack([column, rows - 1 - row], axis=1).astype(np.float32)


def instance_data(matrices: np.ndarray, atlas: np.ndarray, atlas_rows: int) -> bytes:
    """Per-instance rows: the model matrix column-major (as GLSL reads mat4), atlas offset."""
    n = len(matrices)
    rows = np.empty((n, 18), dtype=np.float32)
    rows[:, :16] = np.transpose(matrices, (0, 2, 1)).reshape(n, 16)
    rows[:, 16:] = atlas_offsets(atlas, atlas_rows)
    return rows.tobytes()
