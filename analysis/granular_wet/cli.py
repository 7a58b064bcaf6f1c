"""Command line: python -m granular_wet SUBCOMMAND --help."""

import argparse
import sys
from pathlib import Path


def _campaign(args):
    from . import campaign

    settings, runs = campaign.load(args.file)
    if args.action == "costs":
        campaign.costs(settings, runs)
        return 0
    if args.action == "status":
        done, total = campaign.status(settings, runs)
        print(f"{done}/{total} runs done")
        return 0
    if args.action == "run":
        if args.jobs:
            settings["jobs"] = args.jobs
        try:
            failed = campaign.execute(settings, runs)
        except KeyboardInterrupt:
            return 130
        if failed:
            print(f"{failed} run(s) failed or were skipped; fix and rerun to resume", file=sys.stderr)
            return 1
    if args.action in ("run", "collect"):
        from .report import write_report
        from .results import collect

        rows = collect(settings, runs)
        report = write_report(rows, settings["dir"], f"Campaign {settings['name']}")
        print(f"results: {Path(settings['dir']) / 'results.csv'}\nreport:  {report}")
    return 0


def _report(args):
    from .report import write_report
    from .results import read_results

    rows = read_results(args.results)
    out = args.out or Path(args.results).parent
    print(write_report(rows, out))
    return 0


def _figures(args):
    from .figures import make_all
    from .results import read_results

    rows = read_results(args.results)
    for name, path in make_all(rows, args.out or Path(args.results).parent).items():
        print(f"{name}: {path}")
    return 0


PASSTHROUGH = {"demo": "granular_wet.demo", "restitution": "granular_wet.restitution",
               "rigidity": "granular_wet.rigidity"}


def main(argv=None):
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv and argv[0] in PASSTHROUGH:    # these have their own parsers (and --help)
        return __import__(PASSTHROUGH[argv[0]], fromlist=["main"]).main(argv[1:]) or 0
    p = argparse.ArgumentParser(prog="python -m granular_wet",
                                description="GRANULAR-WET analysis: campaigns, results, figures, reports.")
    from . import __version__

    p.add_argument("--version", action="version", version=f"granular_wet {__version__}")
    sub = p.add_subparsers(dest="command", required=True)
    c = sub.add_parser("campaign", help="run, resume, inspect or collect a sweep described in a TOML file",
                       description="Run (and resume) a campaign file, show its status, or collect its results.")
    c.add_argument("action", choices=["run", "status", "collect", "costs"],
                   help="costs: the wall time of each finished run, and per stage")
    c.add_argument("file", type=Path, help="campaign TOML file (see granular_wet.campaign)")
    c.add_argument("--jobs", type=int, help="runs at a time (default: the file's 'jobs')")
    c.set_defaults(func=_campaign)
    r = sub.add_parser("report", help="Markdown report from a results.csv",
                       description="Write report.md (table + figures) next to a results.csv.")
    r.add_argument("results", type=Path)
    r.add_argument("--out", type=Path)
    r.set_defaults(func=_report)
    f = sub.add_parser("figures", help="figures (PNG + SVG) from a results.csv",
                       description="Make every figure of granular_wet.figures from a results.csv.")
    f.add_argument("results", type=Path)
    f.add_argument("--out", type=Path)
    f.set_defaults(func=_figures)
    sub.add_parser("demo", help="the make demo pipeline (see its --help)")
    sub.add_parser("restitution", help="restitution coefficient of the damping keyword (see its --help)")
    sub.add_parser("rigidity", help="floppy modes and K/K_aff of a contact network (see its --help)")
    args = p.parse_args(argv)
    try:
        return args.func(args) or 0
    except (ValueError, OSError) as err:
        print(f"error: {err}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
