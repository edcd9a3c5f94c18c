"""`bulletnav sonar study`: characterise the sonar models (widths, echo loss and amplitude, gaps,
ghosts, the three models side by side)."""
from __future__ import annotations

from pathlib import Path

from bulletnav.cli.common import (
    add_actions,
    add_json,
    add_plot_format,
    add_seed,
    atomic_write_bytes,
    atomic_write_text,
    emit_json,
    int_in,
    positive_float,
    say,
    writable_path,
)
from bulletnav.cli.outputs import output_dir, planned_dir
from bulletnav.core.sonar.model import MAX_MULTIPATH
from bulletnav.errors import UserError
from bulletnav.studies.sonar_report import run_study

MAX_TRIALS = 1000  # --trials (the default 20 takes a few minutes)
MIN_SWEEP_STEP = 0.1  # [deg] --sweep-step: 150 ping axes per 15 deg sector
MIN_GAP_STEP = 0.001  # [m] --gap-step: 1,500 gaps from 0.10 to 1.60 m


def register(sub) -> None:
    ssub = add_actions(sub, "sonar", "the sonar model: study", "study")
    study = ssub.add_parser("study", help="apparent widths, echo loss and amplitude against incidence, "
                                          "narrowest free gap, ghost share, the models side by side")
    add_seed(study)
    study.add_argument("--out", default="sonar-study", metavar="DIR",
                       help="folder for the CSV files and the figures (default sonar-study)")
    study.add_argument("--trials", type=int_in(1, MAX_TRIALS), default=20, metavar="N",
                       help="scans per setting (echo loss: 5 N pings per incidence); default 20")
    study.add_argument("--sweep-step", type=positive_float, default=0.5, metavar="DEG",
                       help="ping axis step of the width sweep, dividing 15 (default 0.5)")
    study.add_argument("--gap-step", type=positive_float, default=0.02, metavar="M",
                       help="step of the gap search from 0.10 to 1.60 m (default 0.02)")
    add_plot_format(study)
    study.add_argument("--multipath", type=int_in(0, MAX_MULTIPATH), default=2, metavar="N",
                       help="specular bounces the realistic model traces (default 2; 0 = first hits only)")
    add_json(study)
    study.set_defaults(func=_study)


def _out_dir(text: str) -> Path:
    """The --out folder, made now (one level: its parent must exist)."""
    if not (Path(text).exists() or Path(text).is_symlink()):
        writable_path(text, "--out")
    return output_dir(str(planned_dir(text, "--out")), "--out")


def _check_steps(args) -> None:
    ratio = 15.0 / args.sweep_step
    if not MIN_SWEEP_STEP <= args.sweep_step <= 15.0 or abs(ratio - round(ratio)) > 1e-9:
        raise UserError(f"--sweep-step {args.sweep_step:g}: must divide 15 deg and be at least "
                        f"{MIN_SWEEP_STEP:g} deg (e.g. 0.5, 1, 2.5)")
    if not MIN_GAP_STEP <= args.gap_step <= 1.5:
        raise UserError(f"--gap-step {args.gap_step:g}: must lie in [{MIN_GAP_STEP:g}, 1.5] m "
                        "(the gaps span 0.10 to 1.60 m)")


def _study(args) -> int:
    from bulletnav.plots import sonar as plots
    _check_steps(args)
    out = _out_dir(args.out)
    doc, rows, tables = run_study(seed=args.seed, trials=args.trials, sweep_step=args.sweep_step,
                                  gap_step=args.gap_step, multipath=args.multipath)
    for name, text in tables.items():
        atomic_write_text(out / name, text)
    fmt = args.plot_format
    figures = {"sonar_width": plots.width_plot(rows["width"], doc["true_width_deg"], fmt),
               "sonar_echo_loss": plots.echo_loss_plot(rows["loss"], fmt),
               "sonar_gap": plots.gap_plot(rows["gap"], doc["narrowest_free_gap_m"], fmt),
               "sonar_amplitude": plots.amplitude_plot(rows["amplitude"], doc["threshold_db"], fmt),
               "sonar_width_range": plots.width_range_plot(rows["width_range"], rows["true_range"], fmt),
               "sonar_gap_range": plots.gap_range_plot(rows["gap_range"], fmt),
               "sonar_models": plots.models_plot(rows["models"], doc["true_width_deg"], fmt)}
    for name, data in figures.items():
        atomic_write_bytes(out / f"{name}.{fmt}", data)
    if args.json:
        emit_json(doc)
    _summary(doc, out, bool(args.json))
    return 0


def _summary(doc: dict, out: Path, use_json: bool) -> None:
    w, t, g = doc["apparent_width_deg"], doc["true_width_deg"], doc["narrowest_free_gap_m"]
    lines = [f"apparent width [deg]  box: corrugated {w['box']['corrugated']:.1f}, smooth "
             f"{w['box']['smooth']:.1f} (true {t['box']:.1f}); cylinder: corrugated "
             f"{w['cylinder']['corrugated']:.1f}, smooth {w['cylinder']['smooth']:.1f} (true {t['cylinder']:.1f})",
             "echo loss smooth/corrugated: " + ", ".join(f"{r[0]:.0f} deg {r[1]:.2f}/{r[2]:.2f}"
                                                        for r in doc["echo_loss_vs_incidence"][::2]),
             f"narrowest free gap [m]  corrugated {g['corrugated']}, smooth {g['smooth']}",
             "narrowest free gap vs range (corrugated): " + ", ".join(
                 f"{r:g} m -> {gap}" for r, gap in doc["narrowest_free_gap_vs_range_m"]["corrugated"]),
             f"carton lost beyond [deg]: {doc['carton_lost_beyond_deg']}; ghost share in the walled room "
             f"{doc['ghost_share']['walled_room']:.3f} (multipath {doc['multipath']})",
             "box width at 1 m [deg] by model: " + "; ".join(
                 f"{k} {v['box']['corrugated']:.1f}/{v['box']['smooth']:.1f}" for k, v in doc["models"].items()),
             f"files in {out}/"]
    say("\n".join(lines), use_json)
