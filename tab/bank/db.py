"""Opening a TAB database: a SQLite file by default, any SQLAlchemy URL by option.

A file that is missing, is not SQLite, or holds other tables than a TAB's raises a named
error that names it and says that ``--init`` (``init=True``) recreates it. On a SQLite file
the reading operations use a second engine whose connections are opened read-only
(``mode=ro``), so a read cannot write even by mistake; writes run in ``BEGIN IMMEDIATE``
transactions, so a read-modify-write of lft/rgt is atomic against other processes.
"""

from __future__ import annotations

import sqlite3
from dataclasses import dataclass
from pathlib import Path

from sqlalchemy import Engine, create_engine, event, inspect, select
from sqlalchemy.engine import URL, make_url
from sqlalchemy.exc import ArgumentError, DBAPIError, SQLAlchemyError

from core.errors import shown
from tab.bank.schema import SCHEMA_VERSION, TABLE_NAMES, Base, Meta
from core.errors import TabDatabaseCorrupt, TabDatabaseError, TabDatabaseMissing

RECREATE = "--init (init=True) recreates it with the thesis's task trees (its contents are lost)"


@dataclass
class Database:
    """The engines of one TAB: ``write`` for teach/move/delete, ``read`` for the rest."""

    label: str  # the file or the URL (password hidden), for messages
    path: Path | None  # the SQLite file, None for other URLs and in-memory SQLite
    write: Engine
    read: Engine


def open_database(url_or_path: str | Path) -> Database:
    """Engines for a file path or a SQLAlchemy URL (``sqlite:///x.sqlite``, ``postgresql://...``)."""
    text = str(url_or_path)
    if "://" in text:
        try:
            url = make_url(text)
        except ArgumentError as error:
            raise TabDatabaseError(f"TAB database URL {shown(text)}: {error}") from None
    else:
        url = URL.create("sqlite+pysqlite", database=str(Path(text).expanduser()))
    is_file = url.get_backend_name() == "sqlite" and url.database not in (None, "", ":memory:")
    path = Path(url.database).expanduser() if is_file else None
    label = str(path) if path else url.render_as_string(hide_password=True)
    if path is None:
        engine = _engine(url, sqlite=url.get_backend_name() == "sqlite", memory=True)
        return Database(label, None, engine, engine)
    write = _engine(url.set(database=str(path)), sqlite=True)
    uri = path.resolve().as_uri() + "?mode=ro"
    read = _engine(URL.create("sqlite+pysqlite"), sqlite=True, read_only=True,
                   creator=lambda: sqlite3.connect(uri, uri=True, check_same_thread=False))
    return Database(label, path, write, read)


def _engine(url: URL, *, sqlite: bool, memory: bool = False, read_only: bool = False, creator=None) -> Engine:
    options = {"creator": creator} if creator else {}
    if memory and sqlite:
        from sqlalchemy.pool import StaticPool  # one connection: the in-memory database is per connection

        options.update(poolclass=StaticPool, connect_args={"check_same_thread": False})
    try:
        engine = create_engine(url, **options)
    except (ArgumentError, SQLAlchemyError, ImportError) as error:
        raise TabDatabaseError(f"TAB database {url.render_as_string(hide_password=True)}: {error}") from None
    if sqlite:
        @event.listens_for(engine, "connect")
        def _connect(connection, _record):
            connection.isolation_level = None  # SQLAlchemy's "begin" below emits BEGIN itself
            connection.execute("PRAGMA foreign_keys = ON")

        @event.listens_for(engine, "begin")
        def _begin(connection):
            connection.exec_driver_sql("BEGIN" if read_only else "BEGIN IMMEDIATE")
    return engine


def check_present(database: Database) -> None:
    """Refuse a missing file or a directory before any engine touches it."""
    path = database.path
    if path is None:
        return
    if not path.exists():
        raise TabDatabaseMissing(f"TAB database {path}: no such file; {RECREATE}")
    if not path.is_file():
        raise TabDatabaseCorrupt(f"TAB database {path}: not a file (a directory?); expected the path of an SQLite file")


def check_schema(database: Database) -> None:
    """Refuse a file that is not SQLite, lacks a TAB's tables or columns, or has another schema version."""
    where = f"TAB database {database.label}"
    try:
        with database.read.connect() as connection:
            inspector = inspect(connection)
            present = set(inspector.get_table_names())
            missing = sorted(TABLE_NAMES - present)
            if missing:
                held = ", ".join(sorted(present)) or "no tables"
                raise TabDatabaseCorrupt(f"{where}: not a Test Action Bank: it holds {held}, "
                                         f"lacks {', '.join(missing)}; {RECREATE}")
            for name, table in Base.metadata.tables.items():
                columns = {column["name"] for column in inspector.get_columns(name)}
                lacking = sorted(set(table.columns.keys()) - columns)
                if lacking:
                    raise TabDatabaseCorrupt(f"{where}: table {name} lacks columns {', '.join(lacking)}; {RECREATE}")
            version = connection.execute(select(Meta.value).where(Meta.key == "schema_version")).scalar()
    except DBAPIError as error:
        reason = str(error.orig) if error.orig is not None else str(error)
        raise TabDatabaseCorrupt(f"{where}: cannot be read as a TAB database ({reason}); {RECREATE}") from None
    if version != SCHEMA_VERSION:
        raise TabDatabaseCorrupt(f"{where}: schema version {shown(version)}, expected {SCHEMA_VERSION!r}; {RECREATE}")


def recreate(database: Database) -> None:
    """Drop the TAB (the whole SQLite file, or only the TAB's tables on another server) and create it empty."""
    if database.path is not None:
        if database.path.is_dir():
            raise TabDatabaseCorrupt(f"TAB database {database.path}: a directory; expected the path of a file")
        database.write.dispose()
        database.read.dispose()
        for suffix in ("", "-journal", "-wal", "-shm"):
            Path(f"{database.path}{suffix}").unlink(missing_ok=True)
        database.path.parent.mkdir(parents=True, exist_ok=True)
    else:
        Base.metadata.drop_all(database.write)
    Base.metadata.create_all(database.write)
