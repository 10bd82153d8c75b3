"""The NAO at a table in MuJoCo, seen through a rendered 3D camera: a second physical world on the protocols.

An optional extra (``pip install -e ".[mujoco]"``, and an offscreen GL: :mod:`.gl`). The modules, each
with one job: :mod:`.scene` (the MJCF: table, blocks, the NAO V5 from its URDF, the camera), :mod:`.hand`
(the grip), :mod:`.arm` (a NAO arm through the package's IK), :mod:`.physics` (the stepped simulation,
read in the table's plane), :mod:`.camera` (offscreen frames with the 2D camera's perturbations),
:mod:`.truth` (true object states, for scoring only), :mod:`.person` (the demonstrator), :mod:`.film`
(recording) and :mod:`.world` (:class:`MujocoWorld`, the embodiment). See ``docs/world3d.md``.

Nothing here is imported by the rest of the package unless a 3D world is asked for.
"""
