"""Optuna storages from one string: an RDB URL (SQLite, PostgreSQL, MySQL) or a ``.log`` journal file.

What a study needs from its storage and Optuna leaves to the caller: SQLite files that several
workers share (a write timeout instead of "database is locked"), a connect timeout for database
servers, workers that race to create the schema on a new database, heartbeats so the trials of
a dead worker are marked failed, and one-line :class:`~harness.cli.errors.ConfigError` messages
(with the password hidden) for malformed URLs, missing drivers or files, and unreachable servers.
Messages name the ``--storage`` flag, the only way a user passes a storage.
"""

from __future__ import annotations

import time
import warnings
from pathlib import Path
from typing import Any

import optuna
from optuna.storages import BaseStorage
from optuna.storages.journal import JournalFileBackend

from harness.cli.errors import ConfigError


def redacted_url(url: str) -> str:
    """``url`` with its password hidden, for messages and logs (unchanged when it is not a URL)."""
    import sqlalchemy

    try:
        return str(sqlalchemy.engine.make_url(url).render_as_string(hide_password=True))
    except sqlalchemy.exc.ArgumentError:
        return url


def open_storage(url: str, create: bool = True) -> BaseStorage:
    """Open (or create) the storage at ``url``: an RDB URL or a ``.log`` journal file.

    :param create: if false, a missing SQLite or journal file is an error instead of created.
    :raises ConfigError: for a malformed URL, a missing driver or database, or a server that
        cannot be reached (after 10 s).
    """
    import sqlalchemy

    if url.endswith(".log") and "://" not in url:
        path = Path(url)
        if not create and not path.is_file():
            raise ConfigError(f"--storage {url!r}: no such journal file")
        path.parent.mkdir(parents=True, exist_ok=True)
        return optuna.storages.JournalStorage(JournalFileBackend(str(path)))
    try:
        parsed = sqlalchemy.engine.make_url(url)
    except sqlalchemy.exc.ArgumentError:
        raise ConfigError(
            f"--storage {url!r} is not a database URL; use e.g. sqlite:///study.db, "
            "postgresql://user:password@host/db, or a path ending in .log"
        ) from None
    backend = parsed.get_backend_name()
    if backend == "sqlite":
        if not parsed.database:
            raise ConfigError(f"--storage {url!r}: an in-memory SQLite database cannot be shared; name a file")
        if not create and not Path(parsed.database).is_file():
            raise ConfigError(f"--storage {url!r}: no such database file")
        if create:
            Path(parsed.database).parent.mkdir(parents=True, exist_ok=True)
        # Several workers on one SQLite file wait for each other's writes instead of failing.
        engine_kwargs: dict[str, Any] = {"connect_args": {"timeout": 60}}
    else:
        engine_kwargs = {"connect_args": {"connect_timeout": 10}} if backend in ("postgresql", "mysql") else {}
    try:
        return _rdb_storage(url, engine_kwargs)
    except sqlalchemy.exc.NoSuchModuleError:
        raise ConfigError(f"--storage {redacted_url(url)!r}: unknown database type {parsed.drivername!r}") from None
    except ImportError as exc:
        # Optuna re-raises SQLAlchemy's missing-driver error as a plain ImportError; name the module.
        missing = getattr(exc.__cause__, "name", None) or getattr(exc, "name", None) or "?"
        raise ConfigError(
            f"--storage {redacted_url(url)!r} needs the Python driver {missing!r}, which is not installed"
        ) from None
    except (sqlalchemy.exc.SQLAlchemyError, optuna.exceptions.StorageInternalError) as exc:
        cause = getattr(exc, "orig", None) or exc.__cause__ or exc
        reason = " ".join(str(cause).split())[:300]
        raise ConfigError(f"cannot open --storage {redacted_url(url)!r}: {reason}") from None


def close_storage(storage: BaseStorage) -> None:
    """Close the database connections of ``storage`` (a journal file holds none).

    A storage dropped without this leaves its pooled connections to the garbage collector, which
    closes them whenever it runs, each with a ``ResourceWarning`` (psycopg's "deleted while still
    open") raised in whatever code runs then.
    """
    engine = getattr(storage, "engine", None)
    if engine is not None:
        engine.dispose()


#: What a database says when another worker created Optuna's tables (or their version row) a moment earlier.
_SCHEMA_RACE = ("already exists", "duplicate key", "UNIQUE constraint failed", "Duplicate entry")


def _rdb_storage(url: str, engine_kwargs: dict[str, Any], attempts: int = 5) -> optuna.storages.RDBStorage:
    import sqlalchemy

    attempt = 1
    while True:
        try:
            with warnings.catch_warnings():
                # Heartbeats are "experimental" in Optuna 5.1; they are what marks the trials of
                # a worker that died as failed, so they stop counting towards --max-total-trials.
                warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
                return optuna.storages.RDBStorage(
                    url, engine_kwargs=engine_kwargs, heartbeat_interval=60, grace_period=180
                )
        except sqlalchemy.exc.DBAPIError as exc:
            # Workers started together on a new database race to create the schema; the loser
            # finds the tables there when it tries again.
            if attempt >= attempts or not any(text in str(exc) for text in _SCHEMA_RACE):
                raise
            time.sleep(0.5 * attempt)
            attempt += 1
