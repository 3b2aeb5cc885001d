"""Reading the trial records of `btit run`: one reader for every analysis tool.

A results directory holds trials.jsonl (or, committed under paper/results, trials.jsonl.gz),
one JSON object a line (experiments/README.md lists the fields). Every tool reads it here, with
one error behaviour: bad input raises TrialsError, whose message names the file, the line and
the field ("results/dir/trials.jsonl:7: field 'label' missing"), and each command-line tool
prints it and exits with status 2 (EXIT_BAD_INPUT), as btit's own commands do.
"""

import gzip
import json
import os

EXIT_BAD_INPUT = 2


class TrialsError(ValueError):
    """Bad trial records: the message names the file, the line and the field."""


def results_file(path):
    """The trials file of a results directory (trials.jsonl, else trials.jsonl.gz), or path
    itself when it names a file; TrialsError when there is none."""
    file = path
    if os.path.isdir(path):
        file = os.path.join(path, "trials.jsonl")
        if not os.path.exists(file) and os.path.exists(file + ".gz"):
            file += ".gz"
    if not os.path.isfile(file):
        raise TrialsError(f"{file}: no such results file")
    return file


def read_trials(path, required=("label",)):
    """[(source, record)] of a results directory or trials file, in file order, skipping blank
    lines: source is "FILE:LINE". Every record must be a JSON object with the required fields."""
    file = results_file(path)
    opener = gzip.open if file.endswith(".gz") else open
    trials = []
    try:
        with opener(file, "rt", encoding="utf-8") as stream:
            for number, line in enumerate(stream, 1):
                if not line.strip():
                    continue
                source = f"{file}:{number}"
                try:
                    record = json.loads(line)
                except json.JSONDecodeError as error:
                    raise TrialsError(f"{source}: not JSON ({error})") from None
                if not isinstance(record, dict):
                    raise TrialsError(f"{source}: not a JSON object")
                for field in required:
                    if field not in record:
                        raise TrialsError(f"{source}: field '{field}' missing")
                trials.append((source, record))
    except (OSError, UnicodeDecodeError, EOFError) as error:
        raise TrialsError(f"{file}: cannot read ({error})") from None
    return trials


def records(paths, required=("label",)):
    """The records alone of several results directories or trials files, in order."""
    return [record for path in paths for _, record in read_trials(path, required)]
