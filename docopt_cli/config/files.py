"""Reading config files: safe YAML, bounded in size, no duplicate keys, section references.

A mission config is a mapping whose sections (``aircraft``, ``costs``, ``mission``, ...) are
either inline mappings or paths to YAML files of their own, relative to the file that names
them. :func:`load_document` returns plain data and records where each section came from, so
that validation errors can name the file.
"""

from __future__ import annotations

import os
import stat
from pathlib import Path

import yaml

from .errors import ConfigError

#: Largest config file read [bytes].
MAX_FILE_BYTES = 1_000_000
#: Largest number of YAML nodes after expanding aliases (guards against alias bombs).
MAX_NODES = 200_000


class FileProblem(ValueError):
    """A file that cannot be read: missing, not a regular file, unreadable or too large."""


def read_limited(path: Path, limit: int, what: str) -> bytes:
    """The bytes of a regular file, reading at most ``limit`` bytes whatever the file is.

    Devices, FIFOs and folders are refused before anything is read (a FIFO would block, and
    ``/dev/zero`` never ends); the size is checked on what is read, not on what the file
    system reports.

    Raises
    ------
    FileProblem
        With a message that does not repeat the path (callers prefix it).
    """
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0)
    try:
        fd = os.open(path, flags)
    except FileNotFoundError:
        raise FileProblem("no such file") from None
    except IsADirectoryError:
        raise FileProblem("is a folder, not a file") from None
    except OSError as exc:
        raise FileProblem(f"cannot read ({exc.strerror})") from None
    try:
        info = os.fstat(fd)
        if stat.S_ISDIR(info.st_mode):
            raise FileProblem("is a folder, not a file")
        if not stat.S_ISREG(info.st_mode):
            raise FileProblem("is not a regular file (a device, FIFO or socket)")
        chunks, size = [], 0
        while size <= limit:
            chunk = os.read(fd, min(1 << 20, limit + 1 - size))
            if not chunk:
                break
            chunks.append(chunk)
            size += len(chunk)
    except OSError as exc:
        raise FileProblem(f"cannot read ({exc.strerror})") from None
    finally:
        os.close(fd)
    if size > limit:
        raise FileProblem(f"file is too large: {what} are limited to {limit} bytes")
    return b"".join(chunks)


class _SafeLoader(yaml.SafeLoader):
    """PyYAML's safe loader, refusing duplicate keys and documents that expand too far."""

    def construct_mapping(self, node, deep=False):
        if isinstance(node, yaml.MappingNode):
            self.flatten_mapping(node)
            seen: dict = {}
            for key_node, _ in node.value:
                key = self.construct_object(key_node, deep=True)
                try:
                    hash(key)
                except TypeError:
                    raise yaml.constructor.ConstructorError(
                        None, None, "a mapping key must be a plain value", key_node.start_mark
                    ) from None
                if key in seen:
                    raise yaml.constructor.ConstructorError(
                        None, None, f"duplicate key {key!r} (first at line {seen[key] + 1})",
                        key_node.start_mark)
                seen[key] = key_node.start_mark.line
        return super().construct_mapping(node, deep=deep)


def _expanded_size(node, memo, limit):
    """Number of nodes once aliases are expanded, stopping as soon as it passes ``limit``."""
    key = id(node)
    if key in memo:
        return memo[key]
    memo[key] = 1  # cycles (recursive anchors) count once
    if isinstance(node, yaml.SequenceNode):
        children = node.value
    elif isinstance(node, yaml.MappingNode):
        children = [n for pair in node.value for n in pair]
    else:
        children = []
    total = 1
    for child in children:
        total += _expanded_size(child, memo, limit)
        if total > limit:
            break
    memo[key] = total
    return total


def _mark(exc) -> str:
    mark = getattr(exc, "problem_mark", None) or getattr(exc, "context_mark", None)
    if mark is None:
        return ""
    return f" at line {mark.line + 1}, column {mark.column + 1}"


def read_yaml(path: Path):
    """Parse one YAML file safely.

    Raises
    ------
    ConfigError
        For a missing or unreadable file, a file too large, bad YAML (with line and column),
        duplicate keys, unsafe tags, or a document that expands past :data:`MAX_NODES`.
    """
    try:
        data = read_limited(path, MAX_FILE_BYTES, "configs")
    except FileProblem as exc:
        raise ConfigError(f"{path}: {exc}") from None
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError:
        raise ConfigError(f"{path}: not UTF-8 text") from None
    loader = None
    try:
        loader = _SafeLoader(text)
        node = loader.get_single_node()
        if node is None:
            return None
        if _expanded_size(node, {}, MAX_NODES) > MAX_NODES:
            raise ConfigError(f"{path}: the document expands to more than {MAX_NODES} nodes "
                              "(too many aliases)")
        return loader.construct_document(node)
    except yaml.constructor.ConstructorError as exc:
        problem = exc.problem or "cannot construct a value"
        if "could not determine a constructor" in problem:
            problem = f"tag {exc.problem.split('tag ')[-1]} is not allowed (safe YAML only)"
        raise ConfigError(f"{path}: {problem}{_mark(exc)}") from None
    except yaml.YAMLError as exc:
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise ConfigError(f"{path}: invalid YAML: {problem}{_mark(exc)}") from None
    except RecursionError:
        raise ConfigError(f"{path}: the document is nested too deeply") from None
    finally:
        if loader is not None:
            loader.dispose()


def load_document(path, sections):
    """Read a config file and inline the sections given as file paths.

    Parameters
    ----------
    path : str or Path
        The config file.
    sections : iterable of str
        Section names that may be given as a path to a YAML file.

    Returns
    -------
    data : dict
        The config with every referenced section read in.
    sources : dict
        Section name -> the file it came from (for error messages).
    """
    path = Path(path)
    data = read_yaml(path)
    if not isinstance(data, dict):
        kind = "empty" if data is None else f"a {type(data).__name__}"
        raise ConfigError(f"{path}: a config must be a mapping of sections, but the file is "
                          f"{kind}")
    sources = {}
    for name in sections:
        value = data.get(name)
        if not isinstance(value, str):
            continue
        if "\x00" in value or len(value) > 4096:
            raise ConfigError(f"{name}: {value[:60]!r} is not a usable file name")
        ref = path.parent / value
        try:
            same = ref.resolve() == path.resolve()
        except (OSError, RuntimeError):  # a symlink loop
            raise ConfigError(f"{name}: cannot read {value!r} (a symbolic link loop)") from None
        if same:
            raise ConfigError(f"{name}: {value!r} refers back to {path} (a reference loop)")
        if not ref.exists():
            raise ConfigError(f"{name}: referenced file {value!r} not found (looked for {ref})")
        section = read_yaml(ref)
        sources[name] = str(ref)
        if section is not None and not isinstance(section, dict):
            # A section file must hold the section itself; its text is never echoed.
            raise ConfigError(f"{name}: {ref} must hold a mapping of fields, not a "
                              f"{type(section).__name__}")
        data[name] = section
    return data, sources
