"""``intent train-perception``: render training scenes and train the perception network."""
from __future__ import annotations

from intent.harness import json_stdout, out_dir

HELP = "render training scenes from the robot world and train the perception network"


def add_arguments(parser) -> None:
    parser.add_argument("--n", type=int, default=2400,
                        help="random training views to render (default 2400)")
    parser.add_argument("--staged", type=int, default=0, metavar="N",
                        help="staged scenes to render besides: rows staged as the demo stages "
                             "them, seen from the user's camera (default 0)")
    parser.add_argument("--epochs", type=int, default=8, help="passes over the views (default 8)")
    parser.add_argument("--seed", type=int, default=0,
                        help="training seed: scene seeds S*10^6 + i (default 0)")
    parser.add_argument("--out", default=None,
                        help="directory for model.pt + model.json (default: perception/weights)")
    parser.add_argument("--threads", type=int, default=1,
                        help="torch threads (default 1; 2 was slower on the busy shared machine)")
    parser.add_argument("--time-limit", type=float, default=1200.0,
                        help="stop training after this many seconds (default 1200)")
    parser.add_argument("--init", default=None,
                        help="continue training from the weights in this directory")
    parser.add_argument("--lr", type=float, default=3e-3, help="peak learning rate (default 3e-3)")
    parser.add_argument("--balanced-spots", type=float, default=0.0, metavar="P",
                        help="share of crops placed about a spot on an object class drawn "
                             "uniformly from the view's (default 0: spots on random pixels)")
    parser.add_argument("--skip-verifier", action="store_true",
                        help="keep the spot verifier already in --out (with --init)")
    parser.add_argument("--skip-network", action="store_true",
                        help="train the spot verifier only (the network already in --out stays)")
    parser.add_argument("--verifier-epochs", type=int, default=6,
                        help="passes of the spot verifier over its patches (default 6)")
    parser.add_argument("--extra-spots", type=int, default=2,
                        help="spots drawn afresh per view as extra verifier positives (default 2)")
    parser.add_argument("--skip-second-look", action="store_true",
                        help="train no second-look classifier (with --skip-network: keep the one "
                             "in --out; a network trained anew removes it, as it is stale)")
    parser.add_argument("--second-look-epochs", type=int, default=12,
                        help="passes of the second-look classifier over its windows (default 12)")
    parser.add_argument("--second-look-per-view", type=int, default=2,
                        help="objects per view the second look learns from (default 2)")
    parser.add_argument("--cache", default=None,
                        help="an .npz to keep the rendered views in (reused if it matches)")


def run(args) -> int:
    import json
    import shlex
    import sys
    from pathlib import Path

    from perception.errors import PerceptionError
    from perception.labels import LabelSpace
    from perception.laser import SpotDetector
    from perception.second_look import WEIGHTS_FILE as SECOND_LOOK_FILE
    from perception.spot_verifier import train_verifier
    from perception.predictor import DEFAULT_WEIGHTS
    from perception.synth import SynthConfig
    from perception.train import TrainConfig, load_or_render, train

    if args.epochs < 1:
        raise PerceptionError(f"--epochs {args.epochs}: must be ≥ 1")
    if args.skip_network and args.skip_verifier and args.skip_second_look:
        raise PerceptionError("--skip-network, --skip-verifier and --skip-second-look: nothing to train")
    if args.second_look_epochs < 1 or args.second_look_per_view < 1:
        raise PerceptionError("--second-look-epochs and --second-look-per-view: must be ≥ 1")
    if not 0.0 <= args.balanced_spots <= 1.0:
        raise PerceptionError(f"--balanced-spots {args.balanced_spots}: must be in [0, 1]")
    if args.threads < 1:
        raise PerceptionError(f"--threads {args.threads}: must be ≥ 1")
    if args.n < 0 or args.staged < 0 or args.n + args.staged == 0:
        raise PerceptionError(f"--n {args.n} --staged {args.staged}: need a positive number "
                              f"of views to train on")

    def say(message: str) -> None:
        print(message, file=sys.stderr, flush=True)

    labels = LabelSpace.from_world_assets()
    synth = SynthConfig()
    config = TrainConfig(n=args.n, n_staged=args.staged, epochs=args.epochs, seed=args.seed,
                         threads=args.threads, time_limit_s=args.time_limit, lr=args.lr,
                         balanced_spot_p=args.balanced_spots)
    out = out_dir.prepare(args.out or DEFAULT_WEIGHTS)
    data = load_or_render(args.cache, args.n, args.seed, labels, synth, progress=say,
                          n_staged=args.staged, crop=config.crop)
    import torch

    torch.set_num_threads(args.threads)
    if args.skip_verifier and not args.skip_network:   # the network's record keeps the verifier's
        from perception.model import META_FILE
        meta_path = Path(args.init or out) / META_FILE
        try:
            spot_summary = json.loads(meta_path.read_text())["training"]["spot_verifier"]
        except (OSError, ValueError, KeyError, TypeError) as exc:
            raise PerceptionError(f"--skip-verifier: {meta_path} records no verifier ({exc})") from exc
    elif not args.skip_verifier:
        say("training the laser-spot verifier")
        verifier, spot_summary = train_verifier(data.images, data.spots, SpotDetector(),
                                                seed=args.seed, progress=say,
                                                epochs=args.verifier_epochs,
                                                objects=data.objects, extra_spots=args.extra_spots,
                                                spot_core_px=synth.spot_core_px)
        verifier.save(out)
    summary = {"out": str(out)}
    command = "intent " + shlex.join(sys.argv[1:])   # what made the weights, in their record
    if args.skip_network:
        if not args.skip_verifier:
            _record(out, "spot_verifier", {**spot_summary, "command": command})
    else:
        say("training the segmentation network")
        summary.update(train(config, labels, data, out, synth=synth, progress=say,
                             extra={"spot_verifier": spot_summary, "command": command},
                             init=args.init))
        stale = Path(out) / SECOND_LOOK_FILE
        if args.skip_second_look and stale.is_file():   # it learnt on the old network's masks
            stale.unlink()
            say(f"removed {stale}: it was trained on the previous network's masks")
    if not args.skip_verifier:
        summary["spot_verifier"] = spot_summary
    if not args.skip_second_look:
        summary["second_look"] = _train_second_look(args, out, data, labels, synth, say)
    if args.json:
        json_stdout.emit(summary)
    else:
        if "history" in summary:
            last = summary["history"][-1] if summary["history"] else {}
            print(f"trained {len(summary['history'])} epoch(s) in {summary['seconds']} s, "
                  f"final loss {last.get('loss', float('nan')):.4f}")
        if "spot_verifier" in summary:
            v = summary["spot_verifier"]
            print(f"spot verifier: recall {v['train_recall']:.3f}, false positives "
                  f"{v['train_false_positive_rate']:.4f}")
        if "second_look" in summary:
            look = summary["second_look"]
            if look["held_out"]:
                print(f"second look: held-out accuracy {look['held_out_accuracy']:.3f} (the "
                      f"network's on the same windows {look['network_held_out_accuracy']:.3f})")
        print(f"weights in {out}")
    return 0


def _train_second_look(args, out, data, labels, synth, say) -> dict:
    """Train the second look on the masks of the network now in ``out``; record it there."""
    import numpy as np

    from perception.predictor import Predictor
    from perception.second_look import train_second_look, training_examples

    say("making the second look's windows (the network on each view with a fresh spot)")
    predictor = Predictor(out, threads=args.threads)
    windows, truth, network = training_examples(
        data.images, data.objects, predictor, np.random.default_rng([args.seed, 2]),
        per_view=args.second_look_per_view, spot_core_px=synth.spot_core_px, progress=say)
    look, look_summary = train_second_look(windows, truth, network, len(labels.objects),
                                           epochs=args.second_look_epochs, seed=args.seed,
                                           progress=say)
    look.save(out)
    look_summary["per_view"] = args.second_look_per_view
    _record(out, "second_look", look_summary)
    return look_summary


def _record(out, key: str, record: dict) -> None:
    """Write a new verifier's or second look's training record (``key``) into the network's
    model.json in ``out`` (the earlier record is kept under ``replaced``), so the folder's
    record describes the weights it holds."""
    from pathlib import Path

    from perception.model import META_FILE, load_meta, save_meta

    if not (Path(out) / META_FILE).is_file():
        return
    meta = load_meta(out)
    training = meta.training or {}
    old = training.get(key)
    training[key] = {**record, **({"replaced": old} if old else {})}
    meta.training = training
    save_meta(meta, out)
