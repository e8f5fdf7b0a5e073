"""Ray-cast CSG preview: draw a CSG tree without evaluating its booleans.

Each primitive's entry/exit intervals along every pixel's ray are found
analytically (or through a BVH over a leaf's triangles) and combined in 1D by
union, intersection and difference, as OpenSCAD's F5 preview shows a tree.
`rays` makes camera rays and screen footprints, `scene` flattens the tree,
`kernels` (numba: convex leaves, the 1D sweep, lighting) and
`vector` (their numpy twins, same pixels, no numba start-up), `torus` and
`bvh` intersect leaves, `intervals` combines them level by level, `front`
walks a root difference of convex leaves (or a union of such differences)
through a grid instead, `trace` runs the whole cast, `shade` lights it and
`preview` is the public entry point.
"""

from solidgen.csg.raycast.preview import preview, trace_node

__all__ = ["preview", "trace_node"]
