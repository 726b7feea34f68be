"""python3 -m mpcue.report run DIR [--variants NAME ...] | workspace DIR

Exit status: 0 drawn, 1 an error, 3 matplotlib (or numpy) is missing: one line
`mpcue: note: no plots: ...` on stderr says what to install (the caller, `mpcue run`, keeps its
own exit status then)."""

import argparse
import sys

NO_PLOTS = 3


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python3 -m mpcue.report",
                                     description="Figures and HTML reports of mpcue's outputs.")
    sub = parser.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="a run's (or several runs') figures and report.html")
    run.add_argument("dir", help="the --out directory of `mpcue run`")
    run.add_argument("--variants", nargs="+", default=None,
                     help="subdirectories of DIR holding one run each (several runs compared)")
    run.add_argument("--quiet", "-q", action="store_true", help="print nothing but errors")
    ws = sub.add_parser("workspace", help="the figures of `mpcue workspace`")
    ws.add_argument("dir", help="the --out directory of `mpcue workspace`")
    ws.add_argument("--quiet", "-q", action="store_true", help="print nothing but errors")
    args = parser.parse_args(argv)
    missing = [m for m in ("numpy", "matplotlib") if not _importable(m)]
    if missing:
        print(f"mpcue: note: no plots: {' and '.join(missing)} missing for {sys.executable} "
              f"(apt-get install {' '.join('python3-' + m for m in missing)}, or set "
              "MPCUE_PYTHON to a Python 3 that has it)", file=sys.stderr)
        return NO_PLOTS
    import mpcue.report as report

    try:
        if args.command == "workspace":
            written = report.report_workspace(args.dir)
        elif args.variants:
            written = report.report_comparison(args.dir, args.variants)
        else:
            written = report.report_run(args.dir)
    except (OSError, ValueError, KeyError) as e:
        print(f"mpcue: error: report of {args.dir}: {e}", file=sys.stderr)
        return 1
    if not args.quiet:
        print(f"mpcue.report: wrote {len(written)} files into {args.dir}")
    return 0


def _importable(module):
    try:
        __import__(module)
        return True
    except ImportError:
        return False


if __name__ == "__main__":
    sys.exit(main())
