"""The command box of the page (issue 31): type what you would say, see how it was read.

    POST /command         {"text": "bring me a can", "priority": 10}
    POST /command/answer  {"text": "the second", "options": ["SoupCan", ...], "attempt": 1, "priority": 10}

``/command`` classifies the text (``tab.classify``: category, the named steps of its reason),
retrieves the task path and test actions from the Test Action Bank, and grounds its nouns in
the catalogue the worker publishes (item classes, read as words: ``CoffeeCan`` -> "coffee can";
a noun names the classes whose words hold it whole, "can" every can). One class: the goal is
posted as an order, as ``POST /orders`` does. Several: the answer is a question ("Which one:
..."); ``/command/answer`` reads the reply in its context (``tab.dialogue.resolve``: a class
name, an ordinal, a click on an option) and orders the class meant, or asks again at most
``max_reasks`` times, then ends UNRESOLVED with the reason. An object the store lacks is answered
with what it has of the nearest kind. Bad text gets 422 naming the ``CommandError``.
"""

from __future__ import annotations

from typing import Any

from fastapi import FastAPI, HTTPException
from pydantic import BaseModel, ConfigDict, Field

from core.errors import CommandError, KnowplanError


class CommandIn(BaseModel):
    model_config = ConfigDict(extra="forbid")
    text: str = Field(..., max_length=2000, description="the command, as you would say it")
    priority: int = Field(10, ge=0, le=1_000_000, strict=True)


class AnswerIn(BaseModel):
    model_config = ConfigDict(extra="forbid")
    text: str = Field(..., max_length=2000, description="the answer to the robot's question")
    options: list[str] = Field(..., min_length=1, max_length=50, description="the classes the question offered")
    attempt: int = Field(1, ge=1, le=100, strict=True, description="how many times the question was asked")
    priority: int = Field(10, ge=0, le=1_000_000, strict=True)


def _catalogue_classes(board) -> list[str]:
    known = board.part("catalogue")
    if known is None:
        raise HTTPException(503, "the engine is still starting; retry in a few seconds", {"Retry-After": "5"})
    return [c["name"] for c in known["classes"]]


def _meant(nouns: tuple[str, ...], classes: list[str]) -> list[str]:
    """The catalogue classes the nouns name: all words of a noun in the class's words; the
    classes a noun names whole ("coffee can") before those it names by a word."""
    from tab.dialogue import word_tokens
    from tab.ground import words_of

    for noun in nouns:
        said = set(word_tokens(noun))
        exact = [c for c in classes if set(word_tokens(words_of(c))) == said]
        whole = [c for c in classes if said <= set(word_tokens(words_of(c)))]
        if exact or whole:
            return exact or whole
    return []


def add_command_routes(app: FastAPI, services) -> None:
    store, board, worker = services.store, services.board, services.worker

    def order(cls: str, priority: int) -> dict[str, Any]:
        row = store.add("class", cls, priority)
        board.publish("order", {"id": row["id"], "status": "waiting"})
        worker.wake()
        return row

    def ask(options: list[str], attempt: int, prefix: str = "") -> dict[str, Any]:
        from tab.dialogue import Option, question
        from tab.ground import words_of

        text = prefix + question([Option(c, words_of(c)) for c in options])
        board.publish("say", {"text": text})
        return {"status": "question", "question": text, "attempt": attempt,
                "options": [{"cls": c, "words": words_of(c)} for c in options]}

    @app.post("/command", summary="Classify, retrieve and ground a spoken command; order it or ask back")
    def post_command(command: CommandIn) -> dict[str, Any]:
        from knowplan.tab_database import open_default_bank
        from tab.classify import classify
        from tab.dialogue import nearest_kinds
        from tab.ground import words_of
        from tab.lexicon import classifier_params

        try:
            result = classify(command.text)
        except CommandError as error:
            raise HTTPException(422, {"error": type(error).__name__, "msg": str(error)}) from None
        reply: dict[str, Any] = {"classification": {
            "category": result.category, "verb": result.verb, "mapped_from": result.mapped_from,
            "reason": result.reason, "steps": list(result.steps), "nouns": list(result.clues.nouns)}}
        if not result.classified:
            return {**reply, "status": "UNRESOLVED", "reason": f"not a task: {result.reason}"}
        try:
            retrieval = open_default_bank().retrieve(result.category, [*result.clues.nouns, *result.clues.adjectives])
        except KnowplanError as error:
            raise HTTPException(500, {"error": type(error).__name__, "msg": str(error)}) from None
        reply["retrieval"] = {"task": retrieval.task, "path": list(retrieval.path),
                              "test_actions": list(retrieval.test_actions)}
        if result.category not in classifier_params().object_categories:
            return {**reply, "status": "UNRESOLVED",
                    "reason": f"this robot moves objects; {result.category!r} is a task it cannot perform"}
        classes = _catalogue_classes(board)
        meant = _meant(result.clues.nouns, classes)
        if not meant:
            noun = result.clues.nouns[0] if result.clues.nouns else "such thing"
            kinds = nearest_kinds(noun, {c: words_of(c) for c in classes})
            said = f"There is no {noun} here." + (f" Of the nearest kind the store has "
                                                  f"{', '.join('the ' + words_of(c) for c in kinds)}." if kinds else "")
            board.publish("say", {"text": said})
            return {**reply, "status": "UNRESOLVED", "reason": f"nothing in the store is meant: {said}", "say": said}
        if len(meant) == 1:
            return {**reply, "status": "ordered", "order": order(meant[0], command.priority)}
        return {**reply, **ask(meant, 1)}

    @app.post("/command/answer", summary="Answer the robot's question")
    def post_answer(answer: AnswerIn) -> dict[str, Any]:
        from tab.dialogue import Option, dialogue_params, resolve
        from tab.ground import words_of

        classes = _catalogue_classes(board)
        unknown = [c for c in answer.options if c not in classes]
        if unknown:
            raise HTTPException(422, {"error": "unknown_option", "msg": f"unknown option(s) {unknown}; known: "
                                                                        f"{', '.join(classes)}"})
        options = [Option(c, words_of(c)) for c in answer.options]
        index, why = resolve(answer.text, options)
        if index is not None:
            return {"status": "ordered", "chosen": options[index].cls, "reason": why,
                    "order": order(options[index].cls, answer.priority)}
        if answer.attempt >= 1 + dialogue_params().max_reasks:
            return {"status": "UNRESOLVED", "reason": f"no answer fit the question after {answer.attempt} "
                                                       f"questions: {why}"}
        return ask(answer.options, answer.attempt + 1, prefix=f"Sorry, {why}. ")
