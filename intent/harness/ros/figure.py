"""The picture of the ROS graph (``intent ros graph --png FILE``, ``docs/images/ros_graph.png``),
drawn from :mod:`intent.harness.ros.graph` so it cannot drift from the nodes' names."""
from __future__ import annotations

from collections import defaultdict

from intent.harness.ros import graph

# Where each box sits (x, y); the chain's nodes inside the process frame, the rest outside.
LAYOUT = {
    "camera": (-2.2, 3.5), "sim_camera": (0.2, 1.45), "perception": (2.6, 2.6),
    "other detector": (4.0, 4.85), "reasoner": (5.4, 2.6), "executor": (8.2, 3.3),
    "arm driver": (10.9, 1.5), "user interface": (5.4, -0.45),
}
FRAME = ((-0.85, 0.75), (9.25, 4.15))     # the process: lower-left and upper-right corners
SHORT = {"sensor_msgs/msg/Image": "Image", "std_msgs/msg/String": "String",
         "std_srvs/srv/SetBool": "SetBool", "sensor_msgs/msg/JointState": "JointState",
         "trajectory_msgs/msg/JointTrajectory": "JointTrajectory"}
LEFT_OUT = ("/intent/errors",)     # every node publishes it: a footnote, not 4 arrows
LABEL_AT = (0.5, 0.38, 0.62, 0.3, 0.7)    # where along its arrow a label may go, in order


def edges() -> dict[tuple[str, str], list[str]]:
    """``{(from, to): [labels]}``: one arrow per pair, a service from client to server."""
    out: dict[tuple[str, str], list[str]] = defaultdict(list)
    for e in graph.TOPICS:
        if e.name in LEFT_OUT:
            continue
        label = f"{e.name} ({SHORT.get(e.type, e.type)})"
        if e.service:
            for client in e.subscribers:
                for server in e.publishers:
                    out[(client, server)].append(label + " service")
            continue
        for src in e.publishers:
            for dst in e.subscribers:
                out[(src, dst)].append(label)
    return out


def draw_graph(path) -> list:
    """Draw the graph into the PNG ``path``; returns the labels' boxes (display pixels)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import FancyBboxPatch

    fig, ax = plt.subplots(figsize=(13, 7.2))
    ax.set_xlim(-3.0, 11.8)
    ax.set_ylim(-1.5, 5.3)
    ax.axis("off")
    (fx0, fy0), (fx1, fy1) = FRAME
    ax.add_patch(FancyBboxPatch((fx0, fy0), fx1 - fx0, fy1 - fy0, boxstyle="round,pad=0.05",
                                fill=False, ls=":", lw=1.2, ec="0.45"))
    ax.text(fx0 + 0.05, fy1 - 0.08, "intent ros run --sim: one process", fontsize=9,
            color="0.35", va="top")
    pairs = edges()
    renderer, placed = fig.canvas.get_renderer(), []
    for (src, dst), labels in pairs.items():
        (x0, y0), (x1, y1) = LAYOUT[src], LAYOUT[dst]
        back = (dst, src) in pairs
        rad = 0.22 if back else 0.0
        service = any(label.endswith("service") for label in labels)
        ax.annotate("", xy=(x1, y1), xytext=(x0, y0),
                    arrowprops=dict(arrowstyle="-|>", lw=1.3, color="C3" if service else "0.2",
                                    ls="--" if service else "-", shrinkA=30, shrinkB=30,
                                    connectionstyle=f"arc3,rad={rad}"))
        # the label on the curve: arc3 puts its control point at the chord's middle +
        # rad·(dy, −dx) (a quadratic Bézier); at its middle, or further along where that
        # would cover a label already drawn (two arrows crossing)
        dx, dy = x1 - x0, y1 - y0
        cx, cy = (x0 + x1) / 2 + rad * dy, (y0 + y1) / 2 - rad * dx
        norm = max((dx * dx + dy * dy) ** 0.5, 1e-9)
        for t in LABEL_AT:
            def along(a, c, b):
                return (1 - t) ** 2 * a + 2 * (1 - t) * t * c + t * t * b
            lx = along(x0, cx, x1) + (dy / norm * 0.1 if back else 0.0)
            ly = along(y0, cy, y1) - (dx / norm * 0.1 if back else 0.0)
            ha = "center"
            if back and abs(dy) > abs(dx):   # two labels of a vertical pair: one each side
                ha = "right" if lx < (x0 + x1) / 2 else "left"
            text = ax.text(lx, ly, "\n".join(labels), fontsize=7, ha=ha, va="center",
                           color="C3" if service else "0.1",
                           bbox=dict(boxstyle="round,pad=0.15", fc="white", ec="none",
                                     alpha=0.85))
            box = text.get_window_extent(renderer)
            if not any(box.overlaps(other) for other in placed) or t == LABEL_AT[-1]:
                placed.append(box)
                break
            text.remove()
    for name, (x, y) in LAYOUT.items():
        inside = name in graph.NODES
        sim = name in graph.SIM_ONLY or name == "executor"
        face = "#dbe9f6" if inside and not sim else ("#e3f1dc" if inside else "#f2f2f2")
        ax.text(x, y, name + ("\n(--sim)" if sim else ""), ha="center", va="center",
                fontsize=10, weight="bold" if inside else "normal",
                bbox=dict(boxstyle="round,pad=0.5", fc=face,
                          ec="0.2" if inside else "0.5", ls="-" if inside else "--"))
    ax.text(-1.1, -1.2, "Every node also publishes /intent/errors (String: one JSON line per "
            "refused message). Boxes with a dashed edge are outside the process: a real "
            "camera,\nanother detector, a user interface, a real arm's driver (it subscribes "
            "/jaco/joint_trajectory or /intent/accepted in place of the simulated executor). "
            "Dashed red: a service.", fontsize=7.5, color="0.3", va="bottom")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return placed


__all__ = ["draw_graph", "edges", "LAYOUT"]
