"""Study files: run one as `clutchopt run` does (the same study runner and engine: output
folder, jobs, resume, progress on stderr, Ctrl-C stops it cleanly), check one without
running it, and read a finished study's summary, case database and tables with pandas."""

import json
import os
import pathlib
import sqlite3

from . import _clutchopt

__all__ = ["run_study", "check_study", "read_cases", "Study", "StudyStopped"]


class StudyStopped(KeyboardInterrupt):
    """A study run stopped by Ctrl-C (SIGINT), SIGTERM or SIGHUP, as the CLI stops: the cases
    done so far are kept in the case database, partial results are removed, and the message
    says how to continue (``resume=True``). ``signal`` is the signal number."""

    def __init__(self, message, signal):
        super().__init__(message)
        self.signal = signal


def _assignments(set):
    from ._parameters import _value_text
    return [f"{key}={_value_text(key, value)}" for key, value in (set or {}).items()]


def run_study(study_file, out=None, *, jobs=0, resume=False, restart=False, set=None, progress=True, html=True):
    """Runs a study file into an output folder, as ``clutchopt run STUDY`` (the same code).

    study_file : path of the study (TOML); every section is checked before the first runs.
    out : output folder (default ``results/<study name>``, relative to the working directory).
    jobs : threads evaluating the cases of many-case sections (0: all cores), as ``--jobs``.
    resume : continue an interrupted run from its case database (``--resume``).
    restart : discard the case database of an interrupted run and start afresh (``--restart``).
    set : {parameter: value [SI]} applied after the study's own parameters (``--set``).
    progress : progress lines of many-case sections on stderr.
    html : also write the interactive report page index.html into the folder (False: ``--no-html``).

    Returns a :class:`Study` of the folder written, with ``outcome`` = {"folder", "cases",
    "failed_cases", "evaluated_cases", "requirements_not_met"}. Bad input raises InputError
    (nothing written); Ctrl-C raises :class:`StudyStopped` after the clean stop. A study
    whose cases failed or whose requirements were not met (the CLI's exit code 3) returns
    normally: look at ``outcome``.
    """
    if resume and restart:
        raise _clutchopt.InputError("run_study: resume and restart exclude each other (--resume, --restart)")
    if isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 0:
        raise _clutchopt.InputError(f"run_study: jobs: {jobs!r}; allowed: an integer >= 0 (0: all cores)")
    try:
        outcome = _clutchopt.run_study(os.fspath(study_file), "" if out is None else os.fspath(out), _assignments(set),
                                       int(jobs), "resume" if resume else "restart" if restart else "fresh",
                                       bool(progress), bool(html))
    except _clutchopt.StopRequested as stop:
        message, signal = stop.args
        raise StudyStopped(message, signal) from None
    study = Study(outcome["folder"])
    study.outcome = outcome
    return study


def check_study(study_file, *, set=None):
    """Reads and checks every section of a study without running or writing anything, as the
    first step of run_study; raises InputError for the first bad section."""
    _clutchopt.check_study(os.fspath(study_file), _assignments(set))


class Study:
    """A finished study's output folder: ``summary`` (summary.json), the ``sections`` table,
    the cases of its many-case sections (cases.sqlite) and its CSV tables, as DataFrames."""

    def __init__(self, folder):
        self.folder = pathlib.Path(folder)
        self.outcome = None
        summary = self.folder / "summary.json"
        if not summary.is_file():
            raise _clutchopt.InputError(f"{self.folder}: no summary.json; expected the output folder of a finished study")
        with open(summary, encoding="utf-8") as file:
            self.summary = json.load(file)

    def __repr__(self):
        return f"clutchopt.Study({str(self.folder)!r})"

    @property
    def name(self):
        return self.summary.get("name")

    def section_names(self):
        return [section["name"] for section in self.summary.get("sections", [])]

    def section(self, name):
        """The summary of section `name` (its entry in summary.json)."""
        for section in self.summary.get("sections", []):
            if section["name"] == name:
                return section
        raise KeyError(f"{name!r}: no such section; sections: {', '.join(self.section_names())}")

    def sections(self):
        """One row per section: name, kind, folder, title and its scalar figures (status,
        feasible, objective, cases, failed_cases, wall_time_s, ... where the kind has them)."""
        import pandas
        rows = []
        for section in self.summary.get("sections", []):
            row = {key: value for key, value in section.items()
                   if value is None or isinstance(value, (str, int, float, bool))}
            rows.append(row)
        frame = pandas.DataFrame(rows)
        first = [column for column in ("name", "kind", "folder", "title") if column in frame.columns]
        return frame[first + [column for column in frame.columns if column not in first]]

    @property
    def case_database(self):
        """Path of cases.sqlite (None when the study has no many-case section)."""
        path = self.folder / "cases.sqlite"
        return path if path.is_file() else None

    def cases(self, section=None, status=None):
        """The cases of a many-case section as a DataFrame: case_id, status ("done" or
        "failed"), error, seconds, worker, then the section's inputs and outputs (unit in every
        column name, as in cases.sqlite). `section` may be omitted when there is one; `status`
        keeps "done" or "failed" cases only."""
        return read_cases(self.case_database or self.folder / "cases.sqlite", section, status)

    def table(self, section, name):
        """A CSV table of a section's folder (e.g. ``table("quasi_static", "main_effects.csv")``)
        as a DataFrame; column names carry their units."""
        import pandas
        folder = self.section(section).get("folder", section)
        path = self.folder / folder / name
        if not path.is_file():
            available = sorted(p.name for p in (self.folder / folder).glob("*.csv"))
            raise _clutchopt.InputError(f"{path}: no such table; the section's tables are: {', '.join(available)}")
        return pandas.read_csv(path, comment=None, float_precision="round_trip")


def read_cases(database, section=None, status=None):
    """The cases of one section of a case database (cases.sqlite) as a DataFrame; see Study.cases."""
    import pandas
    database = pathlib.Path(database)
    if not database.is_file():
        raise _clutchopt.InputError(f"{database}: no case database; expected the cases.sqlite of a study with many-case "
                                    "sections ([[doe]], [[montecarlo]], ...)")
    connection = sqlite3.connect(f"{database.resolve().as_uri()}?mode=ro", uri=True)
    try:
        sections = [row[0] for row in connection.execute("SELECT section FROM sections ORDER BY position")]
        if section is None:
            if len(sections) != 1:
                raise _clutchopt.InputError(f"{database}: {len(sections)} sections ({', '.join(sections)}); "
                                            "name the one to read (section=...)")
            section = sections[0]
        if section not in sections:
            raise _clutchopt.InputError(f"{database}: no section {section!r}; sections: {', '.join(sections)}")
        if status not in (None, "done", "failed"):
            raise _clutchopt.InputError(f"cases: status {status!r}; allowed: None, 'done' or 'failed'")
        columns = [row[0] for row in connection.execute(
            "SELECT column_name FROM columns WHERE section = ? ORDER BY role = 'output', position", (section,))]
        selected = ["case_id", "status", "error", "seconds", "worker"] + columns
        query = ("SELECT " + ", ".join('"' + name.replace('"', '""') + '"' for name in selected) +
                 " FROM cases WHERE section = ?" + (" AND status = ?" if status else "") + " ORDER BY case_id")
        return pandas.read_sql_query(query, connection, params=(section, status) if status else (section,))
    finally:
        connection.close()
