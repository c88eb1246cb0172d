"""motordyn.Config: the configuration of a run, key by key."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any, Dict, Mapping, Optional, Union

from . import _core

__all__ = ["Config"]

PathLike = Union[str, "os.PathLike[str]"]


def _is_path(source: PathLike) -> bool:
    """A path (or a path-like object), as opposed to the text of a TOML document: text has a
    newline, a `key = value`, or a `[group]` header."""
    if not isinstance(source, str):
        return True
    stripped = source.strip()
    return bool(stripped) and "\n" not in stripped and "=" not in stripped and not stripped.startswith("[")


def _flatten(groups: Mapping[str, Any]) -> Dict[str, Any]:
    return {
        f"{group}.{key}": value
        for group, table in groups.items()
        for key, value in table.items()
    }


class Config:
    """The complete input of a run: the TOML groups ``rotor``, ``bearing``, ``lubricant``,
    ``motor``, ``thermal``, ``air``, ``operating``, ``solver`` and ``analysis``, every key with
    its unit in its name (``rotor.unbalance_eccentricity_um``, ``operating.speed_rpm``).

    ``Config()`` is the embedded default motor (docs/model.md §8): a 5 kg rotor on two 6205
    bearings at 1196 rpm, the coupled case. Keys are changed with :meth:`set` (in place) or
    :meth:`with_` (a new Config), with the checks a file's value gets: an unknown key, a value of
    the wrong type or out of its range raises :class:`motordyn.ConfigError` naming the key, the
    value and the allowed range.

    ``motordyn init`` on the command line prints every key with its unit, range and meaning.
    """

    __slots__ = ("_native",)

    def __init__(self) -> None:
        self._native = _core.NativeConfig()

    @classmethod
    def _wrap(cls, native: _core.NativeConfig) -> "Config":
        c = cls.__new__(cls)
        c._native = native
        return c

    @classmethod
    def from_toml(cls, source: PathLike) -> "Config":
        """A configuration from a TOML file or TOML text, every key optional over the defaults.

        Args:
            source: a path (``str`` or ``pathlib.Path``) to a TOML file, or TOML text (anything
                with a newline, a ``key = value`` or a ``[group]`` header is read as text).

        Raises:
            ConfigError: the text does not parse, or a key or value is refused (the message
                names the file, the key, the value and the allowed range).
            OSError: the file cannot be read.
        """
        if _is_path(source):
            path = os.fspath(source)
            text = Path(path).read_text(encoding="utf-8")
            return cls._wrap(_core.NativeConfig.from_toml(text, path))
        return cls._wrap(_core.NativeConfig.from_toml(str(source), "<string>"))

    def set(self, key: str, value: Any) -> None:
        """Set ``key`` (``"group.key"``) to ``value`` in place, with a file's checks.

        ``value`` is a number, a string or a bool, as the key takes it (an int serves for a
        number; a whole float for a count). The operating keys ``operating.speed_rpm``,
        ``supply_frequency_hz`` and ``slip`` replace their own value and keep the others, then
        the rules of docs/model.md §1 apply. Checks that join several keys run when the
        configuration is used (or by :meth:`validate`).

        Raises:
            ConfigError: unknown key, wrong type, or a value out of the key's range.
        """
        self._native.set(key, value)

    def get(self, key: str) -> Any:
        """The value of ``key`` (``"group.key"``); ``None`` for an optional key that is unset.

        Raises:
            ConfigError: unknown key.
        """
        return self._native.get(key)

    def with_(self, overrides: Optional[Mapping[str, Any]] = None, /, **keys: Any) -> "Config":
        """A new Config with some keys changed; this one is left as it is.

        Keys have a dot, so pass them as a mapping or unpacked from one::

            cfg.with_({"rotor.unbalance_eccentricity_um": 10})
            cfg.with_(**{"rotor.unbalance_eccentricity_um": 10, "operating.speed_rpm": 2096})

        Each key is set as by :meth:`set`, in order, and the result is validated.

        Raises:
            ConfigError: a key or value is refused, or the keys do not fit together.
        """
        new = self.copy()
        for key, value in {**dict(overrides or {}), **keys}.items():
            new._native.set(key, value)
        new._native.validate()
        return new

    def validate(self) -> None:
        """Check every value against its range and the rules that join keys (ball below pitch
        diameter, bore below housing, viscosities in order).

        Raises:
            ConfigError: naming the keys and the values.
        """
        self._native.validate()

    def to_dict(self, flat: bool = False) -> Dict[str, Any]:
        """Every resolved key: ``{group: {key: value}}``, or with ``flat=True``
        ``{"group.key": value}``. Unset optional keys are absent, and so are the
        ``fault`` group and the four ``motor`` eccentricity keys while all of theirs have
        their defaults (:meth:`get` reads them all the same)."""
        groups = self._native.to_dict()
        return _flatten(groups) if flat else groups

    def to_toml(self) -> str:
        """Every resolved key as a TOML document, which :meth:`from_toml` (and
        ``motordyn run --config``) reads back to an equal Config."""
        return self._native.to_toml()

    def copy(self) -> "Config":
        """An independent copy."""
        return Config._wrap(self._native.copy())

    def __copy__(self) -> "Config":
        return self.copy()

    def __deepcopy__(self, memo: Dict[int, Any]) -> "Config":
        return self.copy()

    def __reduce__(self) -> Any:
        return (_from_toml_text, (self.to_toml(),))

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Config):
            return NotImplemented
        return self._native == other._native

    def __repr__(self) -> str:
        default = Config().to_dict(flat=True)
        mine = self.to_dict(flat=True)
        changed = {k: v for k, v in mine.items() if default.get(k) != v}
        changed.update({k: None for k in default if k not in mine})
        return f"Config({changed})" if changed else "Config()"


def _from_toml_text(text: str) -> Config:
    return Config._wrap(_core.NativeConfig.from_toml(text, "<pickle>"))


def native(cfg: Optional[Config]) -> Optional[_core.NativeConfig]:
    """The native configuration of ``cfg`` (``None`` for the default)."""
    if cfg is None:
        return None
    if not isinstance(cfg, Config):
        raise TypeError(f"cfg must be a motordyn.Config or None, not {type(cfg).__name__}")
    return cfg._native
