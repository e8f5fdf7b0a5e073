"""The CSG tree: immutable node types (`nodes`), evaluation to geometry with a
structural cache (`evaluate`), and OpenSCAD's .csg text (`dump`)."""
