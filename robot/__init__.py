"""The simulated Kinova Jaco 2 and its table world in MuJoCo (SPEC §10).

``robot.world`` builds the scene, ``robot.control`` moves the arm, ``robot.primitives``
implements the atomic actions with their success checks, ``robot.executor`` runs a fused
candidate's steps and ``robot.evaluate`` measures success rates. Importing this package
imports nothing heavy; each module imports ``mujoco`` itself.
"""
