"""Small numpy math: projections, view matrices, quaternions, frustum tests (column vectors)."""
