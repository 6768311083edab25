"""Affordance-based intention reasoning for an assistive robot arm.

The Python harness researchers script against (SPEC §8)::

    from intent import Reasoner
    r = Reasoner()                        # stock rule base, no profile
    r.rank({"objects": [{"name": "knife", "confidence": 0.97}]})

Heavy parts (ProbLog, torch, MuJoCo) are imported only when used.
"""

__version__ = "0.1.0"

__all__ = ["Reasoner", "Scene", "IntentError", "__version__"]


def __getattr__(name):
    # Lazy so that `import intent` (and `intent --help`) stays fast.
    if name == "Reasoner":
        from intent.reasoner import Reasoner
        return Reasoner
    if name == "Scene":
        from intent.scene import Scene
        return Scene
    if name == "IntentError":
        from intent.errors import IntentError
        return IntentError
    raise AttributeError(f"module 'intent' has no attribute {name!r}")
