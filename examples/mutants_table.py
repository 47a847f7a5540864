"""The mutation-testing table of docs/reliability.md: reads what `scripts/mutants.sh` left in
mutants.out/<crate>/ (cargo-mutants' outcomes.json and the run's description), prints the score
per crate with its survivors, and with --readme places the table in docs/reliability.md between the
`mutants` markers.

    python3 examples/mutants_table.py [--readme] [--survivors]
"""
import argparse
import datetime
import json
import pathlib
import tomllib
from collections import Counter

from doc_block import place, stamp

ROOT = pathlib.Path(__file__).resolve().parent.parent
OUT = ROOT / "mutants.out"
ORDER = ["dynamics", "control", "fmi2", "model-description", "cosim"]
# The folder of each crate, for counting its equivalent mutants in .cargo/mutants.toml.
FOLDER = {"model-description": "modelDescription"}


def excluded(crate):
    """How many exclude_re entries of .cargo/mutants.toml (equivalent mutants, each with its
    reason) name a file of the crate."""
    config = ROOT / ".cargo" / "mutants.toml"
    if not config.exists():
        return 0
    folder = FOLDER.get(crate, crate)
    patterns = tomllib.loads(config.read_text()).get("exclude_re", [])
    return sum(1 for p in patterns if p.startswith(f"{folder}/"))


def outcomes(run):
    """Counts of one cargo-mutants run by outcome, and the names of the missed mutants."""
    data = json.loads((run / "mutants.out" / "outcomes.json").read_text())
    counts, missed = Counter(), []
    for o in data["outcomes"]:
        if o["scenario"] == "Baseline":
            if o["summary"] != "Success":
                raise SystemExit(f"mutants_table: the unmutated baseline of {run.name} failed its tests "
                                 f"({o['summary']}): no score")
            continue
        counts[o["summary"]] += 1
        if o["summary"] == "MissedMutant":
            missed.append(o["scenario"]["Mutant"]["name"])
    return counts, missed


def runs():
    found = [p for p in OUT.glob("*") if (p / "mutants.out" / "outcomes.json").exists() and (p / "run.txt").exists()]
    return sorted(found, key=lambda p: (ORDER.index(p.name) if p.name in ORDER else len(ORDER), p.name))


def table():
    rows = ["| crate | what ran | mutants | caught | missed | time-outs | unviable | score (caught / caught + missed) "
            "| equivalent, excluded | date |",
            "|---|---|---|---|---|---|---|---|---|---|"]
    survivors = {}
    for run in runs():
        c, missed = outcomes(run)
        total = sum(c.values())
        caught, miss = c["CaughtMutant"], c["MissedMutant"]
        score = f"{100 * caught / (caught + miss):.0f} %" if caught + miss else "n/a"
        when = datetime.date.fromtimestamp((run / "mutants.out" / "outcomes.json").stat().st_mtime).isoformat()
        what = (run / "run.txt").read_text().strip()
        rows.append(f"| `{run.name}` | {what} | {total} | {caught} | {miss} | {c['Timeout']} | {c['Unviable']} "
                    f"| {score} | {excluded(run.name)} patterns | {when} |")
        survivors[run.name] = missed
    if len(rows) == 2:
        raise SystemExit("mutants_table: no run in mutants.out/ (run scripts/mutants.sh first)")
    return "\n".join(rows) + "\n\n" + stamp("scripts/mutants.sh") + "\n", survivors


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--readme", action="store_true", help="place the table in docs/reliability.md")
    ap.add_argument("--survivors", action="store_true", help="also list every missed mutant")
    args = ap.parse_args()
    md, survivors = table()
    print(md)
    if args.survivors:
        for name, missed in survivors.items():
            print(f"{name}: {len(missed)} missed")
            for m in missed:
                print(f"  {m}")
    if args.readme:
        place("mutants", md)


if __name__ == "__main__":
    main()
