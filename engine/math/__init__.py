"""The engine's numpy math, one home for each thing (column vectors, quaternions x, y, z, w):
``quaternions`` (batched builders, products, matrix <-> quaternion), ``transforms`` (compose
and decompose TRS), ``matrices`` (projections, view matrices, camera orientations) and
``frustum`` (planes and visibility tests)."""
