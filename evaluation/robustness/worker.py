"""The child process of ``isolated.py``: ``python -m evaluation.robustness.worker GROUP FOLDER CASE_ID...``.

Builds the group's setup once, runs each case's code and prints one JSON line per case
(``isolated.Result`` fields). Warnings are not errors: a report that loads with skipped
lines warns and still counts as ``ok`` when its check passes.
"""

from __future__ import annotations

import json
import sys
import traceback
import warnings
from pathlib import Path
from typing import Any

import yaml

from evaluation.robustness.bad_inputs import CASES_BY_ID

REPO_ROOT = Path(__file__).resolve().parents[2]
MESSAGE_CHARS = 20_000  # what the parent receives of a message (the test checks the real length)


def prepare_files(folder: Path) -> dict[str, str]:
    """Scratch files every case may name: ``{binary}``, ``{a_file}``, ``{a_dir}``, ..."""
    folder.mkdir(parents=True, exist_ok=True)
    files = {
        "binary": folder / "binary.yaml",
        "latin1": folder / "latin1.yaml",
        "a_file": folder / "plain.txt",
        "a_dir": folder / "a_dir",
        "empty": folder / "empty.yaml",
        "folder": folder,
    }
    files["binary"].write_bytes(bytes(range(256)) * 4)
    files["latin1"].write_bytes("name: caf\xe9\n".encode("latin-1"))
    files["a_file"].write_text("not a directory\n")
    files["a_dir"].mkdir(exist_ok=True)
    files["empty"].write_text("")
    return {name: str(path) for name, path in files.items()}


def grocery_text() -> str:
    return (REPO_ROOT / "domains" / "scenes" / "grocery.yaml").read_text()


def grocery_dict() -> dict[str, Any]:
    """The shipped grocery scene as a dict, to be spoilt by one field per case (read as the
    scene loader reads it: YAML 1.2 booleans, so the key ``on`` stays a string)."""
    from sim.scene.reader import parse_scene_yaml

    return parse_scene_yaml(grocery_text())


def setup(group: str, folder: Path) -> dict[str, Any]:
    """The namespace a group's cases run in."""
    files = prepare_files(folder)
    namespace: dict[str, Any] = {"files": files, "tmp": folder, "grocery_dict": grocery_dict,
                                 "grocery_text": grocery_text,
                                 "write": lambda name, data: _write(folder / name, data),
                                 "write_yaml": lambda name, data: _write(folder / name, yaml.safe_dump(data))}
    if group in ("engine", "run"):
        from knowplan.engine import Engine

        engine = Engine("grocery", seed=0)
        if group == "engine":
            engine.survey()
        namespace.update(engine=engine, kb=engine.kb)
    return namespace


def _write(path: Path, data: str | bytes) -> Path:
    if isinstance(data, bytes):
        path.write_bytes(data)
    else:
        path.write_text(data, encoding="utf-8", errors="surrogatepass")
    return path


def run_case(code: str, namespace: dict[str, Any]) -> dict[str, Any]:
    from core.errors import KnowplanError

    scope = dict(namespace)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            exec(compile(code, "<case>", "exec"), scope)
    except AssertionError as error:
        return {"outcome": "wrong_answer", "message": f"check failed: {error}"[:MESSAGE_CHARS]}
    except KnowplanError as error:
        return {"outcome": "named_error", "types": [c.__name__ for c in type(error).__mro__],
                "message": _text(error)}
    except BaseException as error:  # noqa: BLE001  (the point is to see every escape)
        tail = "".join(traceback.format_exception(error)[-3:])
        return {"outcome": "raw_exception", "types": [c.__name__ for c in type(error).__mro__],
                "message": f"{_text(error)}\n{tail}"[:MESSAGE_CHARS]}
    return {"outcome": "ok"}


def _text(error: BaseException) -> str:
    """The message; a too-long one keeps its length visible (the test asserts on it)."""
    text = str(error)
    return text if len(text) <= MESSAGE_CHARS else text[:MESSAGE_CHARS] + f"... <{len(text)} chars>"


def main(argv: list[str]) -> None:
    group, folder, case_ids = argv[0], Path(argv[1]), argv[2:]
    namespace = setup(group, folder)
    for case_id in case_ids:
        verdict = run_case(CASES_BY_ID[case_id].code, namespace)
        print(json.dumps({"id": case_id, **verdict}), flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
