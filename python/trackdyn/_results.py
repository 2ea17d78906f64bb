"""Result objects: dicts (r["series"]) with attribute access (r.series), a "did you mean" for unknown
names, and to_dataframe() (pandas, Debian's python3-pandas) where the result is a table."""
from . import _trackdyn as _native


class UnknownName(KeyError):
    """An output, column or result field that does not exist (a KeyError); the message names the closest."""

    def __str__(self):
        return str(self.args[0]) if self.args else ""


def unknown(kind, name, known):
    known = [str(k) for k in known]
    hint = _native.suggest(str(name), known)
    shown = ", ".join(known[:12]) + (", ..." if len(known) > 12 else "")
    return UnknownName(f"no {kind} {name!r}" + (f" (did you mean {hint}?)" if hint else "") + f"; {kind}s: {shown}")


class Table(dict):
    """{name: value} whose missing names raise UnknownName with a "did you mean"."""

    kind = "column"

    def __missing__(self, key):
        raise unknown(self.kind, key, self.keys())


class Outputs(Table):
    kind = "output"


def _dataframe(columns, index=None):
    try:
        import pandas
    except ImportError as e:  # pragma: no cover - depends on the machine
        raise ImportError("to_dataframe() needs pandas (Debian: apt-get install python3-pandas)") from e
    return pandas.DataFrame(columns, index=index)


class Result(Table):
    """A result: r["series"] and r.series alike (the dict stays a dict); unknown fields raise UnknownName."""

    kind = "result field"

    def __getattr__(self, name):
        if name.startswith("__"):
            raise AttributeError(name)
        try:
            return self[name]
        except KeyError as e:
            raise AttributeError(str(e)) from None

    def __dir__(self):
        return sorted(set(super().__dir__()) | {k for k in self.keys() if isinstance(k, str) and k.isidentifier()})


class RunResult(Result):
    """A transient run (trackdyn.run): ``to_dataframe()`` is its time series, one row per output instant."""

    def to_dataframe(self):
        """The series as a pandas DataFrame: a column per output (units in ``units``), t_s first."""
        return _dataframe(dict(self["series"]))

    to_pandas = to_dataframe


class SweepResult(Result):
    """A study (trackdyn.sweep): ``to_dataframe()`` is its table, one row per case."""

    def to_dataframe(self):
        """The table as a pandas DataFrame indexed by case."""
        t = dict(self["table"])
        return _dataframe(t, index=t.get("case"))

    to_pandas = to_dataframe


class SteadyResult(Result):
    """A steady-state sweep (trackdyn.steady_sweep): ``to_dataframe()`` is steady.csv's table."""

    def to_dataframe(self):
        """One row per case: every column of steady.csv, status, message, beyond_low_speed_validity."""
        n = len(self["status"])
        cols = {k: v for k, v in self.items()
                if k in self["units"] or k in ("status", "message", "beyond_low_speed_validity")}
        return _dataframe({k: list(v) if len(v) == n else v for k, v in cols.items()})

    to_pandas = to_dataframe
