"""Local Sphinx extension of the arso-bench documentation.

- ``arso-cli``: the command-line reference, generated at build time from the argparse parser
  that ``python -m arso_bench`` itself uses (:func:`arso_bench.cli.main.build_parser`), so
  that no help text is copied by hand. One section per subcommand: its help, its usage, each
  option with its help (defaults as argparse expands them) and its example.
- ``suite-table``: the median over a suite's instances of a ``summary.csv`` column (by
  default ``evals_to_0.1``) per optimizer and N, with the share of instances where it is
  finite, read from a committed store when the page is built, so that no such number is
  copied by hand.
- A check that the API reference documents every name of ``arso_bench.__all__``: a name
  added to the public API without a page entry is a build warning (an error under ``-W``).
"""
from __future__ import annotations

import argparse
import csv
import math
import os
import statistics
from collections import defaultdict

from docutils import nodes
from docutils.parsers.rst import directives
from sphinx.util import logging
from sphinx.util.docutils import SphinxDirective

logger = logging.getLogger(__name__)

# argparse wraps help to the terminal; a fixed width makes the build the same everywhere.
WIDTH = "88"


def _subcommands(parser: argparse.ArgumentParser):
    """(name, subparser, one-line help) for each subcommand, in the parser's order."""
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            helps = {choice.dest: choice.help for choice in action._choices_actions}
            for name, sub in action.choices.items():
                yield name, sub, helps.get(name, "")


def _options(parser: argparse.ArgumentParser):
    """(invocation, help) for each argument but -h, as ``--help`` would print them."""
    formatter = parser._get_formatter()
    for action in parser._actions:
        if isinstance(action, argparse._HelpAction) or action.help == argparse.SUPPRESS:
            continue
        invocation = formatter._format_action_invocation(action)
        text = formatter._expand_help(action) if action.help else ""
        yield invocation, " ".join(text.split())


def _usage(parser: argparse.ArgumentParser) -> str:
    """The usage lines without argparse's "usage: " prefix, continuation lines dedented."""
    prefix = "usage: "
    lines = parser.format_usage().strip().splitlines()
    if not lines[0].startswith(prefix):
        return "\n".join(lines)
    return "\n".join([lines[0][len(prefix):]]
                     + [line[len(prefix):] if line.startswith(" " * len(prefix)) else line
                        for line in lines[1:]])


def _literal(text: str) -> nodes.literal_block:
    block = nodes.literal_block(text, text)
    block["language"] = "text"
    return block


class CliReference(SphinxDirective):
    """``.. arso-cli::`` -- every subcommand of ``arso-bench``, from the parser itself."""

    has_content = False

    def run(self):
        # The parser lives in the installed package, not in a source file Sphinx watches:
        # read this page again at every build.
        self.env.note_reread()
        saved = os.environ.get("COLUMNS")
        os.environ["COLUMNS"] = WIDTH
        try:
            from arso_bench.cli.main import build_parser
            parser = build_parser()
            result = [_literal(_usage(parser))]
            overview = nodes.bullet_list()
            for name, sub, help_text in _subcommands(parser):
                para = nodes.paragraph()
                para += nodes.literal(name, name)
                para += nodes.Text(f": {help_text}")
                overview += nodes.list_item("", para)
            result.append(overview)
            for name, sub, help_text in _subcommands(parser):
                result.append(self._section(name, sub, help_text))
        finally:
            if saved is None:
                os.environ.pop("COLUMNS", None)
            else:
                os.environ["COLUMNS"] = saved
        return result

    def _section(self, name, sub, help_text):
        section_id = nodes.make_id(f"cli-{name}")
        section = nodes.section(ids=[section_id])
        title = nodes.title()
        title += nodes.literal(f"arso-bench {name}", f"arso-bench {name}")
        section += title
        section += nodes.paragraph(text=(sub.description or help_text).strip())
        section += _literal(_usage(sub))
        options = list(_options(sub))
        if options:
            dl = nodes.definition_list()
            for invocation, text in options:
                item = nodes.definition_list_item()
                term = nodes.term()
                term += nodes.literal(invocation, invocation)
                item += term
                item += nodes.definition("", nodes.paragraph(text=text or "-"))
                dl += item
            section += dl
        if sub.epilog:
            example = sub.epilog.strip()
            if example.startswith("example: "):
                example = example[len("example: "):]
            section += nodes.paragraph(text="Example:")
            block = nodes.literal_block(example, example)
            block["language"] = "console"
            section += block
        # Register the section so that {ref} targets such as cli-run resolve.
        std = self.env.get_domain("std")
        std.note_hyperlink_target(section_id, self.env.docname, section_id,
                                  f"arso-bench {name}")
        return section


def _table(header, rows):
    """A docutils table from a header row and body rows of strings."""
    table = nodes.table()
    group = nodes.tgroup(cols=len(header))
    table += group
    for _ in header:
        group += nodes.colspec(colwidth=1)

    def row(cells):
        r = nodes.row()
        for cell in cells:
            r += nodes.entry("", nodes.paragraph(text=cell))
        return r

    head = nodes.thead()
    head += row(header)
    body = nodes.tbody()
    for cells in rows:
        body += row(cells)
    group += head
    group += body
    return table


class SuiteTable(SphinxDirective):
    """``.. suite-table:: ../results/NAME/summary.csv`` with ``:n: 2,4,8``.

    Per optimizer and N: the median over the store's instances of ``:column:`` (infinite
    where a run never got there) and, in brackets, the share of instances where it is
    finite; '-' where the median is infinite (fewer than half got there). An optimizer
    column with none of these N (a suite's free column, run at N = 1 only) has no row.
    """

    required_arguments = 1
    option_spec = {"n": directives.unchanged_required, "column": directives.unchanged}

    def run(self):
        rel, path = self.env.relfn2path(self.arguments[0])
        self.env.note_dependency(rel)
        column = self.options.get("column", "evals_to_0.1")
        Ns = [int(v) for v in self.options["n"].split(",")]
        cells = defaultdict(list)
        with open(path, newline="") as f:
            for record in csv.DictReader(f):
                cells[record["optimizer"], int(record["N"])].append(float(record[column]))
        rows = []
        for optimizer in sorted({o for o, _ in cells}):
            out = [optimizer]
            for N in Ns:
                values = cells.get((optimizer, N))
                if not values:
                    out.append("")
                    continue
                share = sum(math.isfinite(v) for v in values) / len(values)
                median = statistics.median(values)
                shown = f"{median:.0f}" if math.isfinite(median) else "-"
                out.append(f"{shown} ({share:.0%})")
            if any(out[1:]):  # a column run at none of these N (a family's N = 1) is left out
                rows.append(out)
        return [_table(["optimizer"] + [f"N = {N}" for N in Ns], rows)]


def check_public_api(app, env):
    """Every name of arso_bench.__all__ but __version__ has an entry in the API reference."""
    import arso_bench
    documented = set(env.get_domain("py").objects)
    for name in arso_bench.__all__:
        if name.startswith("__"):
            continue
        if f"arso_bench.{name}" not in documented:
            logger.warning("arso_bench.%s is in arso_bench.__all__ but not in the API "
                           "reference (docs/api.rst)", name)


def setup(app):
    app.add_directive("arso-cli", CliReference)
    app.add_directive("suite-table", SuiteTable)
    app.connect("env-check-consistency", check_public_api)
    return {"version": "1", "parallel_read_safe": True, "parallel_write_safe": True}
