"""Running the trained network on camera frames: per-pixel object and part probabilities."""
from __future__ import annotations

import functools
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from perception.frames import as_rgb_uint8
from perception.labels import LabelSpace

#: The weights shipped with the package (written by ``intent train-perception``).
DEFAULT_WEIGHTS = Path(__file__).resolve().parent / "weights"


@dataclass
class Prediction:
    """Network output over a region of the frame: the whole frame, or a window of it.

    The maps cover frame pixels ``[y0, y0 + h) × [x0, x0 + w)`` with ``origin = (x0, y0)``;
    a frame pixel (x, y) is map pixel (x − x0, y − y0). Outside the region every pixel is
    background (:meth:`full` gives frame-sized maps).
    """

    object_prob: np.ndarray   # h×w×(1+n_objects) softmax
    part_prob: np.ndarray     # h×w×(1+n_parts) softmax
    origin: tuple[int, int] = (0, 0)
    frame_shape: tuple[int, int] | None = None   # (H, W); None: the maps are the whole frame

    @functools.cached_property
    def objects(self) -> np.ndarray:
        """h×w object class (argmax; 0 = background)."""
        return self.object_prob.argmax(axis=2).astype(np.uint8)

    @functools.cached_property
    def parts(self) -> np.ndarray:
        """h×w part class (argmax; 0 = no functional part)."""
        return self.part_prob.argmax(axis=2).astype(np.uint8)

    def without_objects(self, classes) -> "Prediction":
        """The prediction with the object ``classes`` (1-based) ruled out: their
        probabilities are set to 0 and every pixel's distribution renormalised over the
        rest, ``P'(c) = P(c) / (1 − Σ_{r ∈ R} P(r))`` for c ∉ R. A pixel the ruled-out
        classes held completely becomes background."""
        classes = sorted({int(c) for c in classes})
        if not classes:
            return self
        prob = self.object_prob.copy()
        prob[..., classes] = 0.0
        total = prob.sum(axis=2, keepdims=True)
        empty = total[..., 0] <= 0
        prob[empty, 0], total[empty] = 1.0, 1.0
        return Prediction(prob / total, self.part_prob, self.origin, self.frame_shape)

    def full(self) -> "Prediction":
        """The same prediction on frame-sized maps (background outside the region)."""
        if self.frame_shape is None or (tuple(self.frame_shape) == self.object_prob.shape[:2]
                                        and self.origin == (0, 0)):
            return self
        h, w = self.frame_shape
        x0, y0 = self.origin
        wh, ww = self.object_prob.shape[:2]
        maps = []
        for window in (self.object_prob, self.part_prob):
            whole = np.zeros((h, w, window.shape[2]), np.float32)
            whole[..., 0] = 1.0
            whole[y0:y0 + wh, x0:x0 + ww] = window
            maps.append(whole)
        return Prediction(*maps)


class Predictor:
    """Loads the weights once; ``predict(frame)`` runs the network on one RGB frame.

    A frame of another size than the network was trained on is resized to it, and the
    probability maps are resized back, so callers always work in frame pixels.

    ``threads`` sets torch's (process-wide) thread count; 1 by default: on the shared 2-core
    machine a second thread made inference up to 10× *slower* (thread barriers waiting on a
    busy core), and the spot verifier's tiny batches even more so.
    """

    def __init__(self, weights_dir=None, threads: int = 1):
        import torch

        from perception import model as model_mod

        from perception.second_look import SecondLook
        from perception.spot_verifier import SpotVerifier

        torch.set_num_threads(max(1, int(threads)))
        directory = weights_dir or DEFAULT_WEIGHTS
        self.net, self.meta = model_mod.load(directory)
        model_mod.fold_batch_norm(self.net)   # inference only: ~15 % faster, same outputs
        #: the laser-spot verifier trained with these weights (None if the folder has none)
        self.spot_verifier = SpotVerifier.load(directory)
        self.labels = LabelSpace(tuple(self.meta.objects), tuple(self.meta.parts))
        #: the second-look classifier trained on these weights' masks (None if none)
        self.second_look = SecondLook.load(directory, len(self.meta.objects))
        self._torch = torch
        self._to_tensor = model_mod.to_tensor

    @classmethod
    def from_net(cls, net, labels: LabelSpace, input_hw: tuple[int, int]) -> "Predictor":
        """Wrap an in-memory network (training's validation, tests)."""
        import torch

        from perception import model as model_mod

        self = cls.__new__(cls)
        self.net = net
        self.meta = model_mod.ModelMeta(list(labels.objects), list(labels.parts), tuple(input_hw))
        self.labels = labels
        self.spot_verifier = None
        self.second_look = None
        self._torch = torch
        self._to_tensor = model_mod.to_tensor
        return self

    def predict(self, image, native: bool = False) -> Prediction:
        """The network on the whole ``image``: a frame, resized to the frames the network was
        trained for (``meta.input_hw``) and back if it is of another size; with ``native``,
        at the image's own resolution (a window cut from such a frame)."""
        import cv2

        rgb = as_rgb_uint8(image)
        h, w = rgb.shape[:2]
        th, tw = (h, w) if native else self.meta.input_hw
        x = rgb if (h, w) == (th, tw) else cv2.resize(rgb, (tw, th), interpolation=cv2.INTER_AREA)
        po, pp = self._softmax_maps(x)
        if (h, w) != (th, tw):
            po = cv2.resize(po, (w, h), interpolation=cv2.INTER_LINEAR)
            pp = cv2.resize(pp, (w, h), interpolation=cv2.INTER_LINEAR)
        return Prediction(np.ascontiguousarray(po), np.ascontiguousarray(pp))

    def predict_window(self, image, x: float, y: float, size: tuple[int, int]) -> Prediction:
        """The network on the ``size`` (h, w) window of the frame about (x, y), shifted to lie
        inside the frame, at the frame's own resolution: a :class:`Prediction` of the window
        (its ``origin`` is the window's corner; outside it every pixel is background).

        The network is fully convolutional and was trained on crops of this kind at the
        resolution of the frames it was trained for (``meta.input_hw``), so a window about the
        laser spot gives the attended object's maps at a fraction of a whole frame's cost. A
        frame of another size than ``meta.input_hw``, or smaller than the window, is predicted
        whole (:meth:`predict`, resized to the network's size and back).
        """
        rgb = as_rgb_uint8(image)
        h, w = rgb.shape[:2]
        wh, ww = size
        if (h, w) != tuple(self.meta.input_hw) or wh > h or ww > w:
            return self.predict(rgb)
        x0, y0 = window_origin((h, w), x, y, size)
        po, pp = self._softmax_maps(rgb[y0:y0 + wh, x0:x0 + ww])
        return Prediction(po, pp, origin=(x0, y0), frame_shape=(h, w))

    def _softmax_maps(self, rgb: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The network's H×W×C softmax maps (object, part) of one uint8 RGB image."""
        with self._torch.inference_mode():
            lo, lp = self.net(self._to_tensor(rgb[None]))
            return tuple(self._torch.softmax(logits[0], 0).permute(1, 2, 0).numpy()
                         for logits in (lo, lp))


def window_origin(frame_hw: tuple[int, int], x: float, y: float,
                  size: tuple[int, int]) -> tuple[int, int]:
    """``(x0, y0)`` of the ``size`` (h, w) window centred on (x, y) and shifted to lie inside a
    frame of ``frame_hw`` (h, w) pixels (the window must fit in the frame)."""
    h, w = frame_hw
    wh, ww = size
    return (int(np.clip(round(x) - ww // 2, 0, w - ww)),
            int(np.clip(round(y) - wh // 2, 0, h - wh)))
