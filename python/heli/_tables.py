"""Named columns with units (heli.Table) and the results of commands (heli.Result)."""

import numpy as np


class Table(dict):
    """Columns of equal length by name, each a 1-D numpy array, with their units.

    table["north"] is a column, table.units["north"] its unit ("m"; "1" for dimensionless);
    table.meta holds what the source says about itself (a flight log's metadata lines).
    Columns keep the order they were written in; to_structured() gives one numpy structured
    array of them.
    """

    def __init__(self, columns=(), units=None, meta=None):
        super().__init__(columns)
        self.units = dict(units or {})
        self.meta = dict(meta or {})

    @classmethod
    def _from_columns(cls, table, meta=None):
        """From the C++ side's (names, units, values[column, row])."""
        names, units, values = table
        return cls(zip(names, values), dict(zip(names, units)), meta)

    @property
    def columns(self):
        return list(self.keys())

    def __len__(self):
        """The number of rows."""
        for column in self.values():
            return len(column)
        return 0

    def to_structured(self):
        """One numpy structured array, a field per column (dtype of each column kept)."""
        dtype = [(name, np.asarray(column).dtype if np.asarray(column).dtype != object else "U64")
                 for name, column in self.items()]
        out = np.empty(len(self), dtype=dtype)
        for name, column in self.items():
            out[name] = column
        return out

    def __repr__(self):
        shown = ", ".join("%s[%s]" % (n, self.units.get(n, "")) for n in list(self)[:8])
        more = ", ..." if len(self.keys()) > 8 else ""
        return "<heli.Table %d rows x %d columns: %s%s>" % (len(self), len(self.keys()), shown, more)


class Result(dict):
    """The JSON a command writes (FIT.json, check-log --json, ...) as a dict, with the
    numbers it is made of as attributes (arrays and tables)."""

    def __init__(self, json, **arrays):
        super().__init__(json)
        for name, value in arrays.items():
            setattr(self, name, value)
        self._arrays = sorted(arrays)

    def __repr__(self):
        return "<heli.Result keys: %s; arrays: %s>" % (", ".join(list(self)[:10]), ", ".join(self._arrays))
