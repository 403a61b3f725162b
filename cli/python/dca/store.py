"""A dca store (SQLite) read as pandas DataFrames.

The store is opened read-only, so reading it while ``dca study`` writes is
safe (WAL mode); its tables and columns are those of the schema the
project documents (db/SCHEMA.md).
"""

import json
import os
import sqlite3

from . import _dca


class Store:
    """Read-only view of a store: runs, samples, studies, calibrations, fits,
    snapshots."""

    def __init__(self, path):
        path = os.fspath(path)
        if not os.path.isfile(path):
            raise FileNotFoundError(f"store '{path}' does not exist")
        self.path = path
        uri = "file:" + _quote(os.path.abspath(path)) + "?mode=ro"
        try:
            self._db = sqlite3.connect(uri, uri=True)
            version = self._db.execute("PRAGMA user_version").fetchone()[0]
        except sqlite3.DatabaseError as e:
            raise _dca.StoreError(
                f"'{path}' is not a dca store (SQLite: {e})") from None
        mine = _dca.version_info()["schema_version"]
        if version > mine:
            raise _dca.StoreError(
                f"database '{path}' has schema version {version}, newer than "
                f"this dca ({mine}): use the dca that wrote it")
        if version < mine:
            raise _dca.StoreError(
                f"database '{path}' has schema version {version}; this dca "
                f"reads {mine}: open it once with dca.study or dca study "
                f"--plan to migrate it")

    def close(self):
        self._db.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def _frame(self, sql, params=()):
        import pandas as pd
        return pd.read_sql_query(sql, self._db, params=params)

    def tables(self):
        """The store's table names."""
        rows = self._db.execute(
            "SELECT name FROM sqlite_master WHERE type = 'table' "
            "ORDER BY name").fetchall()
        return [r[0] for r in rows]

    def studies(self):
        return self._frame("SELECT * FROM studies ORDER BY id")

    def runs(self, study=None):
        """One row per run: the runs table with each summary value as a
        column. With study (a name), only its runs, each with its point in
        the study as columns (full scene paths, e.g. "substrate.speed")."""
        import pandas as pd
        if study is None:
            df = self._frame("SELECT * FROM runs ORDER BY id")
            points = None
        else:
            df = self._frame(
                "SELECT r.*, sr.point_json FROM runs r "
                "JOIN study_runs sr ON sr.run_id = r.id "
                "JOIN studies s ON s.id = sr.study_id WHERE s.name = ? "
                "GROUP BY r.id ORDER BY r.id", (study,))
            if df.empty and not self._db.execute(
                    "SELECT 1 FROM studies WHERE name = ?",
                    (study,)).fetchone():
                names = [r[0] for r in self._db.execute(
                    "SELECT DISTINCT name FROM studies ORDER BY name")]
                raise ValueError(f"study '{study}' is not in '{self.path}' "
                                 f"(it has: {', '.join(names) or 'none'})")
            points = pd.DataFrame(
                [json.loads(p) for p in df.pop("point_json")], index=df.index)
        summary = pd.DataFrame(
            [json.loads(s) for s in df["summary_json"]], index=df.index)
        summary = summary.rename(
            columns={c: "summary." + c for c in summary.columns
                     if c in df.columns})
        parts = [df.drop(columns=["summary_json"]), summary]
        if points is not None:
            parts.append(points)
        return pd.concat(parts, axis=1)

    def samples(self, run_id=None):
        """Every probe sample (all runs, or those of run_id: an id or a
        list), every value of the sample as a column."""
        import pandas as pd
        sql = "SELECT run_id, seq, t, step, data_json FROM samples"
        params = ()
        if run_id is not None:
            ids = [int(run_id)] if isinstance(run_id, (int,)) or hasattr(
                run_id, "__index__") else [int(i) for i in run_id]
            sql += " WHERE run_id IN (%s)" % ",".join("?" * len(ids))
            params = tuple(ids)
        df = self._frame(sql + " ORDER BY run_id, seq", params)
        data = pd.DataFrame([json.loads(d) for d in df.pop("data_json")],
                            index=df.index)
        data = data.drop(columns=[c for c in data.columns if c in df.columns])
        return pd.concat([df, data], axis=1)

    def _results(self, table):
        df = self._frame(f"SELECT * FROM {table} ORDER BY id")
        df["result"] = [json.loads(r) for r in df.pop("result_json")]
        return df

    def calibrations(self):
        """Calibrations (alpha1 -> gamma, alpha2 -> theta_s): one row each,
        the result as a dict in column "result"."""
        return self._results("calibrations")

    def fits(self):
        """Power-law fits and inversions: one row each, the result as a dict
        in column "result"."""
        return self._results("fits")

    def snapshots(self):
        """Each stored run's final state: run_id, t, n (the arrays by
        snapshot(run_id))."""
        return self._frame("SELECT run_id, t, n FROM snapshots ORDER BY run_id")

    def snapshot(self, run_id):
        """A run's final particle state: x, y (float32, m) and phase (0
        liquid, 1 solid) in particle-id order, and t."""
        import numpy as np
        row = self._db.execute(
            "SELECT t, x, y, phase FROM snapshots WHERE run_id = ?",
            (int(run_id),)).fetchone()
        if row is None:
            raise KeyError(f"run {run_id} has no snapshot in '{self.path}'")
        t, x, y, phase = row
        return {"t": t, "x": np.frombuffer(x, dtype="<f4"),
                "y": np.frombuffer(y, dtype="<f4"),
                "phase": np.frombuffer(phase, dtype=np.uint8)}


def _quote(path):
    from urllib.parse import quote
    return quote(path)
