#!/usr/bin/env python3
"""The standalone check's rule for cited documents, on small trees it is given."""
import os
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import check_standalone  # noqa: E402


def tree(files):
    """A temporary folder holding files {path: text}; returns (root, paths)."""
    root = tempfile.mkdtemp()
    for path, text in files.items():
        os.makedirs(os.path.join(root, os.path.dirname(path)), exist_ok=True)
        with open(os.path.join(root, path), "w", encoding="utf-8") as f:
            f.write(text)
    return root, sorted(files)


class CitedDocuments(unittest.TestCase):
    def missing(self, files):
        root, paths = tree(files)
        return check_standalone.missing_documents(root, paths)

    def test_a_document_that_exists_passes_in_every_form(self):
        self.assertEqual(self.missing({
            "docs/SPEC.md": "the spec",
            "algorithms/README.md": "see docs/SPEC.md, [spec](../docs/SPEC.md) and SPEC.md",
            "algorithms/x/Policy.h": "// the rules: docs/SPEC.md; ../README.md lists this file",
        }), [])

    def test_a_missing_document_is_reported_with_its_line(self):
        hits = self.missing({
            "docs/SPEC.md": "",
            "algorithms/README.md": "fine\nthe descriptor of DESIGN.md\n",
            "algorithms/x/Policy.h": "// hooks (STYLE.md)\n// docs/EXTENDING.md walks through it",
        })
        self.assertEqual(len(hits), 3, hits)
        self.assertTrue(hits[0].startswith("algorithms/README.md:2: cites 'DESIGN.md'"), hits)
        self.assertIn("algorithms/x/Policy.h:1: cites 'STYLE.md'", hits[1])
        self.assertIn("algorithms/x/Policy.h:2: cites 'docs/EXTENDING.md'", hits[2])

    def test_outputs_placeholders_and_links_outside_are_not_citations(self):
        self.assertEqual(self.missing({
            "docs/SPEC.md": "",
            "README.md": "writes results/quick/README.md and out/theorem1.md; "
                         "report.py -o report.md --setup FILE.md; https://example.org/X/ABOUT.md",
            "scripts/run.sh": "report > \"$out/README.md\"",
        }), [])

    def test_a_name_a_script_writes_is_an_output(self):
        self.assertEqual(self.missing({
            "docs/SPEC.md": "",
            "scripts/study.sh": "replicate > \"$out/REPLICATION.md\"; cp x paper/replication.md",
            "README.md": "the study's REPLICATION.md and paper/replication.md",
        }), [])
        hits = self.missing({"docs/SPEC.md": "", "scripts/study.sh": "echo REPLICATION.md",
                             "README.md": "REPLICATION.md, DESIGN.md"})
        self.assertEqual([h.split(":")[0] + " " + h.split("'")[1] for h in hits],
                         ["README.md DESIGN.md"], hits)

    def test_fuzz_inputs_and_results_cite_nothing(self):
        self.assertEqual(self.missing({
            "docs/SPEC.md": "",
            "tests/fuzz/corpus/world/seed": "GHOST.md",
            "paper/results/x/notes.md": "docs/GHOST.md",
        }), [])


if __name__ == "__main__":
    unittest.main()
