#!/usr/bin/python3
"""Fuzz the command line and the parameter files of livebridge.

Each run takes a shipped scene (prm/ and prm/verification/), mutates its
text or its command line (a value, a name, the structure, raw bytes, the
options), shortens it (Time/End time, Output/Interval and at most three
phase-field steps on the command line, before the mutations, so a mutation
may undo them) and runs it in a
fresh output directory. Only the contract is asserted:

  * the exit code is 0, 1 or 2 (no crash: no signal, no other code);
  * on exit 1 or 2, stderr is exactly one line;
  * on exit 2, the output directory was not created;
  * the run ends within --timeout seconds (no hang).

  fuzz_cli.py LIVEBRIDGE SOURCE_DIR [--seed N] [--runs N] [--budget SECONDS]
              [--timeout SECONDS] [--work DIR]

Prints one line per finding (with the files that reproduce it, kept in the
work directory) and a summary; exits 1 if there was a finding.
"""
import argparse
import glob
import os
import random
import shutil
import subprocess
import sys
import time

VALUES = ["", "-1", "0", "1", "2", "0.5", "1e300", "-1e300", "1e-300", "nan",
          "inf", "-inf", "abc", "true", "false", "1,2", "3 4", "0x10",
          "99999999999999999999", "-0", "1e5", "1e-9", "ode", "quasistatic",
          "phasefield", "tissue", "double well", "tissue obstacle", "bdf2",
          "ida", "explicit euler", "cartesian", "3", "20", "x" * 300,
          "\u00b5m", "\\", "$HOME", "../..", "/", "/dev/null", "a\tb"]
OPTIONS = ["--set", "--output", "--overwrite", "--quiet", "--resume", "--help",
           "--version", "--print-parameters", "--bogus", "-", "--set=",
           "--output=", ""]
SHORT = ["--set", "Time/End time=0.02", "--set", "Output/Interval=0.01",
         "--set", "Phase field/Time stepping/Maximum steps=3"]


def mutate_text(rng, text):
    """One mutation of a parameter file's text; returns (text, what)."""
    lines = text.split("\n")
    sets = [i for i, line in enumerate(lines) if line.strip().startswith("set ")]
    kind = rng.choice(["value", "value", "name", "structure", "bytes"])
    if kind == "value" and sets:
        i = rng.choice(sets)
        head = lines[i].split("=")[0]
        value = rng.choice(VALUES + ["%g" % rng.uniform(-1e3, 1e3),
                                     "%g" % 10 ** rng.uniform(-12, 12)])
        lines[i] = head + "= " + value
        return "\n".join(lines), "value %r in %r" % (value, head.strip())
    if kind == "name" and sets:
        i = rng.choice(sets)
        line = lines[i]
        j = rng.randrange(4, max(5, line.find("=")))
        lines[i] = line[:j] + rng.choice("xZ_ #{}|") + line[j + 1:]
        return "\n".join(lines), "name %r" % lines[i].strip()
    if kind == "structure":
        i = rng.randrange(len(lines))
        action = rng.choice(["delete", "duplicate", "swap", "include",
                             "subsection", "end"])
        if action == "delete":
            del lines[i]
        elif action == "duplicate":
            lines.insert(i, lines[i])
        elif action == "swap":
            j = rng.randrange(len(lines))
            lines[i], lines[j] = lines[j], lines[i]
        elif action == "include":
            lines.insert(i, "include " + rng.choice(
                ["mutated.prm", "nowhere.prm", "/dev/null", ""]))
        elif action == "subsection":
            lines.insert(i, "subsection " + rng.choice(["Geometry", "X", ""]))
        else:
            lines.insert(i, "end")
        return "\n".join(lines), "structure: %s at line %d" % (action, i + 1)
    data = bytearray(text.encode("latin-1"))
    for _ in range(rng.randint(1, 8)):
        position = rng.randrange(len(data) + 1)
        data[position:position] = bytes([rng.randrange(256)])
    return data.decode("latin-1"), "bytes"


def mutate_command_line(rng):
    """Extra options: (arguments, what)."""
    arguments = []
    for _ in range(rng.randint(1, 3)):
        option = rng.choice(OPTIONS)
        arguments.append(option)
        if option == "--set":
            arguments.append(rng.choice([
                "Geometry/Aggregate radius=" + rng.choice(VALUES),
                "Mesh/Max level=" + rng.choice(VALUES),
                "Phase field/Interface width=" + rng.choice(VALUES),
                "Model/Level=" + rng.choice(VALUES),
                "Nope/Nothing=1", "=", "/=", "Geometry/=1", "Geometry",
                "Time/End time=" + rng.choice(VALUES)]))
        elif option in ("--output", "--resume"):
            arguments.append(rng.choice(["", "/proc/nope", "out dir", "mutated.prm", "."]))
    return arguments, "options %r" % arguments


def run_one(exe, prm_text, arguments, directory, timeout):
    os.makedirs(directory)
    prm = os.path.join(directory, "mutated.prm")
    with open(prm, "w", encoding="latin-1") as f:
        f.write(prm_text)
    out = os.path.join(directory, "out")
    command = [exe] + SHORT + arguments
    if not any(a in ("--output", "--resume") or a.startswith("--output=")
               for a in arguments):
        command += ["--output", out]
    command.append("mutated.prm")
    start = time.monotonic()
    try:
        process = subprocess.run(command, cwd=directory, capture_output=True,
                                 timeout=timeout)
    except subprocess.TimeoutExpired:
        return command, None, b"", time.monotonic() - start, out
    return (command, process.returncode, process.stderr,
            time.monotonic() - start, out)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("livebridge")
    parser.add_argument("source_dir")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--runs", type=int, default=1000000)
    parser.add_argument("--budget", type=float, default=60.0,
                        help="stop starting runs after this many seconds")
    parser.add_argument("--timeout", type=float, default=120.0)
    parser.add_argument("--work", default="fuzz")
    args = parser.parse_args()
    rng = random.Random(args.seed)
    scenes = sorted(glob.glob(os.path.join(args.source_dir, "prm", "*.prm")) +
                    glob.glob(os.path.join(args.source_dir, "prm",
                                           "verification", "*.prm")))
    # latin-1 maps bytes to characters one to one: the files come back as
    # they were, mutations included
    texts = {s: open(s, encoding="latin-1").read() for s in scenes}
    shutil.rmtree(args.work, ignore_errors=True)
    exe = os.path.abspath(args.livebridge)
    start = time.monotonic()
    counts, findings, n = {}, 0, 0
    while n < args.runs and time.monotonic() - start < args.budget:
        scene = rng.choice(scenes)
        text, arguments = texts[scene], []
        if rng.random() < 0.75:
            text, what = mutate_text(rng, text)
        else:
            arguments, what = mutate_command_line(rng)
        directory = os.path.join(os.path.abspath(args.work), "%05d" % n)
        command, rc, stderr, wall, out = run_one(
            exe, text, arguments, directory, args.timeout)
        n += 1
        lines = stderr.decode("utf-8", "replace").strip("\n").split("\n")
        problem = None
        if rc is None:
            problem = "no exit within %g s" % args.timeout
        elif rc not in (0, 1, 2):
            problem = "exit code %d" % rc
        elif rc in (1, 2) and (len(lines) != 1 or not lines[0]):
            problem = "%d lines on stderr" % len(lines)
        elif rc == 2 and os.path.exists(out):
            problem = "exit 2 with the output directory created"
        counts[rc] = counts.get(rc, 0) + 1
        if problem:
            findings += 1
            print("FINDING %s: %s (%s, %s); command and files in %s"
                  % (problem, os.path.relpath(scene, args.source_dir), what,
                     lines[-1][:200] if lines else "", directory), flush=True)
            with open(os.path.join(directory, "command"), "w") as f:
                f.write(" ".join(repr(c) for c in command) + "\n")
        else:
            shutil.rmtree(directory, ignore_errors=True)
    print("fuzz: %d runs in %.0f s (seed %d), exit codes %s, %d findings"
          % (n, time.monotonic() - start, args.seed,
             dict(sorted(counts.items(), key=lambda kv: str(kv[0]))),
             findings))
    return 1 if findings else 0


if __name__ == "__main__":
    sys.exit(main())
