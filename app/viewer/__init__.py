"""The viewer: a robot, its torque overlays, lecture frames and trace vectors in a 3-D scene.

* :mod:`.overlays` — the overlay geometry as numpy arrays (world frame, m; N·m → arc angle), no
  drawing library: reusable by any view (viser here, a meshcat notebook view later);
* :mod:`.scene` — the viser adapter (:class:`~.scene.RobotScene`), with :mod:`.arrows`;
* :mod:`.geometry` — link meshes (URDF) and shapes (DH robots) as trimesh pieces;
* :mod:`.colors` — part colours from the notation table; :mod:`.camera`, :mod:`.stepper_view`.

Nothing here imports ``app.api``; importing the package imports none of its modules (so that
``app.viewer.overlays`` loads without trimesh or viser).
"""
