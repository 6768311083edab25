"""Perception: laser spot, object class and functional parts from camera frames → scene JSON.

The paper uses YOLOv8 (laser spot, object class) and Mask R-CNN (functional parts). Nothing can
be downloaded here, so this package renders its own training data from the robot's MuJoCo world
(:mod:`perception.synth`), trains a small two-headed segmentation network on the CPU
(:mod:`perception.model`, :mod:`perception.train`), finds the laser spot with OpenCV
(:mod:`perception.laser`) and turns what the camera saw into the scene JSON of SPEC §8
(:mod:`perception.scene_builder`, :mod:`perception.pipeline`). Detections from any other
detector enter through :mod:`perception.adapters`.

Importing this package is cheap: torch, cv2 and mujoco are imported by the modules that use
them.
"""
