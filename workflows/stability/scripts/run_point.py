#!/usr/bin/python3
"""One grid point of a workflow: run livebridge into DIRECTORY, or resume the
run it holds from its newest checkpoint, and mark the point done.

    run_point.py --livebridge EXE --prm FILE --level L --R0 UM --C C
                 --end-time H --contact-angle DEG [--ranks N] [--set S]...
                 --directory DIR

DIR/done.json (a copy of summary.json) is written only when the run
completed; a run that failed or was interrupted leaves it out, so the
workflow runs the point again, and then, if DIR/checkpoint holds a complete
checkpoint, the run goes on from it (livebridge --resume DIR) instead of
starting over. Exit code: livebridge's (0, 1, 2, 128 + signal).
"""
import argparse
import glob
import json
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "..",
                                "postprocess"))
import livebridge_io as lio  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--livebridge", required=True)
    parser.add_argument("--prm", required=True)
    parser.add_argument("--level", required=True,
                        choices=("ode", "quasistatic", "phasefield"))
    parser.add_argument("--R0", type=float, required=True)
    parser.add_argument("--C", type=float, required=True)
    parser.add_argument("--end-time", type=float, required=True)
    parser.add_argument("--contact-angle", type=float, default=90.0)
    parser.add_argument("--ranks", type=int, default=1)
    parser.add_argument("--set", action="append", default=[])
    parser.add_argument("--directory", required=True)
    args = parser.parse_args()

    directory = args.directory
    os.makedirs(os.path.dirname(os.path.abspath(directory)), exist_ok=True)
    done = os.path.join(directory, "done.json")
    if os.path.exists(done):
        os.remove(done)
    command = ["mpirun", "-np", str(args.ranks)] if args.ranks > 1 else []
    command.append(args.livebridge)
    resume = bool(glob.glob(os.path.join(directory, "checkpoint", "*",
                                         "complete")))
    if resume:
        command += ["--quiet", "--resume", directory]
    else:
        sets = ["Model/Level=" + args.level,
                "Geometry/Aggregate radius=%.10g" % args.R0,
                "Geometry/Compression ratio=%.10g" % args.C,
                "Geometry/Plate gap=0",
                "Mechanics/Contact angle=%.10g" % args.contact_angle,
                "Time/End time=%.10g" % args.end_time] + args.set
        for s in sets:
            command += ["--set", s]
        command += ["--quiet", "--overwrite", "--output", directory, args.prm]
    environment = dict(os.environ,
                       **(lio.MPI_ENVIRONMENT if args.ranks > 1 else {}))
    print(("resuming " if resume else "running ") + " ".join(command),
          file=sys.stderr)
    rc = subprocess.run(command, env=environment).returncode
    summary = os.path.join(directory, "summary.json")
    if rc == 0 and os.path.exists(summary):
        with open(summary, encoding="utf-8") as f:
            status = json.load(f).get("status")
        if status == "completed":
            shutil.copyfile(summary, done + ".tmp")
            os.replace(done + ".tmp", done)
            return 0
    return rc if rc != 0 else 1


if __name__ == "__main__":
    sys.exit(main())
