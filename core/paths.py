"""Where the data folders of the checkout are (ontology/, domains/)."""

from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parents[1]
ONTOLOGY_DIR = REPO_ROOT / "ontology"
DOMAINS_DIR = REPO_ROOT / "domains"
SCENES_DIR = DOMAINS_DIR / "scenes"
PDDL_DIR = DOMAINS_DIR / "pddl"
RULES_DIR = REPO_ROOT / "kb" / "rules"
