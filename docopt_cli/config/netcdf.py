"""The header of a NetCDF file, read without its data: dimensions and the type and shape of
each variable, so that a file's size in memory is known (and refused) before xarray expands it.

Classic files (CDF-1, CDF-2 and CDF-5, the formats of ``scipy.io.netcdf_file``) are parsed here,
every count bounded by the bytes the file still holds; NetCDF4 files (HDF5) through the netCDF4
package, whose ``Dataset`` reads metadata only.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass, field
from pathlib import Path


class HeaderError(ValueError):
    """A file whose header cannot be read as NetCDF (the message does not repeat the path)."""


@dataclass(frozen=True)
class Variable:
    """One variable of a NetCDF header: its dimensions, whether it holds numbers, and the size
    of one item [bytes]."""

    dims: tuple[str, ...]
    numeric: bool
    itemsize: int
    kind: str  # e.g. "float", "double", "char", "string"


@dataclass(frozen=True)
class Header:
    """Dimensions (name -> length) and variables (name -> :class:`Variable`) of a NetCDF file,
    and the format (``"classic"`` or ``"netcdf4"``, the xarray engine that reads it)."""

    format: str
    dims: dict[str, int] = field(default_factory=dict)
    variables: dict[str, Variable] = field(default_factory=dict)

    def items(self, name: str) -> int:
        """Number of items of a variable (the product of its dimensions' lengths)."""
        n = 1
        for d in self.variables[name].dims:
            n *= self.dims[d]
        return n


#: nc_type -> (name, bytes per item, numeric) of the classic formats.
_TYPES = {1: ("byte", 1, True), 2: ("char", 1, False), 3: ("short", 2, True),
          4: ("int", 4, True), 5: ("float", 4, True), 6: ("double", 8, True),
          7: ("ubyte", 1, True), 8: ("ushort", 2, True), 9: ("uint", 4, True),
          10: ("int64", 8, True), 11: ("uint64", 8, True)}
_HDF5_MAGIC = b"\x89HDF\r\n\x1a\n"
#: Longest name in a header [bytes].
MAX_NAME = 256


class _Reader:
    def __init__(self, data: bytes, version: int):
        self.data, self.pos, self.version = data, 4, version

    def take(self, n: int) -> bytes:
        if n < 0 or self.pos + n > len(self.data):
            raise HeaderError("its header is cut short (a truncated or damaged file)")
        out = self.data[self.pos:self.pos + n]
        self.pos += n
        return out

    def int32(self) -> int:
        return struct.unpack(">i", self.take(4))[0]

    def count(self, each: int) -> int:
        """A non-negative count (64-bit in CDF-5) of items of at least ``each`` bytes, bounded
        by what the file still holds."""
        n = struct.unpack(">q", self.take(8))[0] if self.version == 5 else self.int32()
        if n < 0 or n * each > len(self.data) - self.pos:
            raise HeaderError(f"its header declares {n} items where the file cannot hold them "
                              "(a damaged file)")
        return n

    def name(self) -> str:
        n = self.count(1)
        if n > MAX_NAME:
            raise HeaderError(f"its header has a name of {n} bytes")
        raw = self.take(n)
        self.take(-n % 4)
        try:
            return raw.decode("utf-8")
        except UnicodeDecodeError:
            raise HeaderError("its header has a name that is not UTF-8") from None

    def tagged_list(self, tag: int, each: int) -> int:
        found = self.int32()
        n = self.count(each)
        if found == 0 and n == 0:
            return 0
        if found != tag:
            raise HeaderError("its header is damaged (an unexpected tag)")
        return n

    def attributes(self) -> None:
        for _ in range(self.tagged_list(0x0C, 12)):
            self.name()
            nc_type = self.int32()
            if nc_type not in _TYPES:
                raise HeaderError(f"its header has an attribute of unknown type {nc_type}")
            size = self.count(_TYPES[nc_type][1]) * _TYPES[nc_type][1]
            self.take(size + (-size % 4))


def _classic(data: bytes) -> Header:
    version = data[3]
    if version not in (1, 2, 5):
        raise HeaderError(f"is a NetCDF classic file of unknown version {version}")
    r = _Reader(data, version)
    if version == 5:  # numrecs, or STREAMING (all ones)
        numrecs = struct.unpack(">q", r.take(8))[0]
    else:
        numrecs = struct.unpack(">I", r.take(4))[0]
        numrecs = -1 if numrecs == 0xFFFFFFFF else numrecs
    dims: dict[str, int] = {}
    names: list[str] = []
    for _ in range(r.tagged_list(0x0A, 8)):
        name = r.name()
        length = r.count(0) if version == 5 else r.int32()
        if length < 0:
            raise HeaderError(f"its dimension {name!r} has a negative length")
        if length == 0:  # the record dimension: its length is the number of records
            length = max(numrecs, 0)
        dims[name] = length
        names.append(name)
    r.attributes()
    variables: dict[str, Variable] = {}
    for _ in range(r.tagged_list(0x0B, 16)):
        name = r.name()
        ids = [r.count(0) if version == 5 else r.int32() for _ in range(r.count(4))]
        if any(not 0 <= i < len(names) for i in ids):
            raise HeaderError(f"its variable {name!r} names a dimension that does not exist")
        r.attributes()
        nc_type = r.int32()
        if nc_type not in _TYPES:
            raise HeaderError(f"its variable {name!r} has an unknown type {nc_type}")
        r.take(8 if version == 5 else 4)  # vsize
        r.take(4 if version == 1 else 8)  # begin
        kind, size, numeric = _TYPES[nc_type]
        variables[name] = Variable(tuple(names[i] for i in ids), numeric, size, kind)
    return Header("classic", dims, variables)


def _netcdf4(path: Path) -> Header:
    try:
        import netCDF4
    except ImportError:
        raise HeaderError("is a NetCDF4 (HDF5) file, which needs the netCDF4 package: pip "
                          "install 'doc-aero[netcdf]' (or pip install netCDF4)") from None
    import numpy as np

    try:
        with netCDF4.Dataset(str(path), "r") as ds:
            dims = {str(n): len(d) for n, d in ds.dimensions.items()}
            variables = {}
            for n, v in ds.variables.items():
                dtype = v.dtype
                if dtype is str or not isinstance(dtype, np.dtype):
                    variables[str(n)] = Variable(tuple(map(str, v.dimensions)), False, 8,
                                                 "string")
                    continue
                numeric = dtype.kind in "iuf"
                variables[str(n)] = Variable(tuple(map(str, v.dimensions)), numeric,
                                             int(dtype.itemsize),
                                             dtype.name if numeric else "char")
    except HeaderError:
        raise
    except Exception as exc:  # netCDF4 and HDF5 raise OSError, RuntimeError, KeyError...
        reason = str(exc).strip().splitlines()[0][:100] if str(exc).strip() else \
            type(exc).__name__
        raise HeaderError(f"cannot be read as NetCDF4 ({reason})") from None
    return Header("netcdf4", dims, variables)


def read_header(path: Path, data: bytes) -> Header:
    """The header of a NetCDF file whose bytes are ``data``.

    Raises
    ------
    HeaderError
        For a file that is not NetCDF, a damaged header, or a NetCDF4 file without the netCDF4
        package (naming the extra to install).
    """
    if data[:3] == b"CDF" and len(data) >= 4:
        return _classic(data)
    if data[:8] == _HDF5_MAGIC:
        return _netcdf4(path)
    raise HeaderError("cannot be read as NetCDF: it starts with neither CDF nor the HDF5 "
                      "signature")
