"""Where the data folders of the checkout are (ontology/, domains/)."""

from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parents[1]
ONTOLOGY_DIR = REPO_ROOT / "ontology"
DOMAINS_DIR = REPO_ROOT / "domains"
SCENES_DIR = DOMAINS_DIR / "scenes"
PDDL_DIR = DOMAINS_DIR / "pddl"
RULES_DIR = REPO_ROOT / "kb" / "rules"


def user_cache_dir(name: str) -> Path | None:
    """A writable folder ``name`` for data a process may reuse from an earlier one (never
    the checkout: it may be read-only, and files there would be shipped): under
    ``$KNOWPLAN_CACHE_DIR``, else ``$XDG_CACHE_HOME/knowplan``, else ``~/.cache/knowplan``;
    None when none of them can be written (callers then keep what they make in memory)."""
    import os

    if os.environ.get("KNOWPLAN_CACHE_DIR"):
        base = Path(os.environ["KNOWPLAN_CACHE_DIR"])
    else:
        base = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "knowplan"
    folder = base / name
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError:
        return None
    return folder if os.access(folder, os.W_OK) else None
