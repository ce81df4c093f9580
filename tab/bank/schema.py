"""The TAB's tables (thesis section 4.2.3, Figure 4.11) as SQLAlchemy 2.x models.

The thesis keeps one task-tree table per category (``pass_tree_structure``, ...); here one
``tasks`` table holds the four trees, each numbered 1..2n on its own (``category_id`` is part
of every lft/rgt index), so a fifth category needs no new table. The thesis stores a task's
clue as its name; here clues have their own indexed tables (``task_clues``, ``clue_words``)
so that a task may have synonyms and several-word clues, and a clue lookup is an index probe
at any tree size. ``depth`` (root 0) is kept with lft/rgt: it ranks matches by specificity
and lets an ancestor be found per level through an index instead of scanning the tree.
"""

from __future__ import annotations

from sqlalchemy import ForeignKey, Index, Integer, String, UniqueConstraint
from sqlalchemy.orm import DeclarativeBase, Mapped, mapped_column

SCHEMA_VERSION = "1"
TEXT_CHARS = 200  # names, clues and test-action texts are at most this long (tab.bank.checks)


class Base(DeclarativeBase):
    pass


class Meta(Base):
    """Marks the file as a TAB of a schema version (a SQLite file of other tables has none)."""

    __tablename__ = "tab_meta"
    key: Mapped[str] = mapped_column(String(40), primary_key=True)
    value: Mapped[str] = mapped_column(String(TEXT_CHARS))


class TaskCategory(Base):
    """Figure 4.13: the four typical tasks and their keyword verb."""

    __tablename__ = "task_categories"
    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    name: Mapped[str] = mapped_column(String(TEXT_CHARS))
    verb: Mapped[str] = mapped_column(String(TEXT_CHARS), unique=True)
    index_prefix: Mapped[str] = mapped_column(String(40), unique=True)  # "2.2": task indices 2.2.N
    next_task_number: Mapped[int] = mapped_column(Integer)  # N of the next taught task's index


class Task(Base):
    """A node of a category's task tree in the nested set model (Figures 4.14-4.17)."""

    __tablename__ = "tasks"
    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    idx: Mapped[str] = mapped_column(String(60), unique=True)  # the thesis's "Idex", e.g. 2.2.19
    name: Mapped[str] = mapped_column(String(TEXT_CHARS))  # as taught, verbatim
    name_key: Mapped[str] = mapped_column(String(TEXT_CHARS))  # casefolded: lookups ignore case
    category_id: Mapped[int] = mapped_column(ForeignKey("task_categories.id"))
    lft: Mapped[int] = mapped_column(Integer)
    rgt: Mapped[int] = mapped_column(Integer)
    depth: Mapped[int] = mapped_column(Integer)  # 0 at the root
    __table_args__ = (
        UniqueConstraint("category_id", "name_key", name="uq_task_name_per_tree"),
        # lft/rgt are not UNIQUE: a shift updates rows one by one and would collide midway.
        Index("ix_tasks_category_lft", "category_id", "lft", "rgt"),
        Index("ix_tasks_category_rgt", "category_id", "rgt"),
        Index("ix_tasks_category_depth_lft", "category_id", "depth", "lft"),
        Index("ix_tasks_name_key", "name_key"),
    )


class TaskClue(Base):
    """One clue of a task: a word, or several words that must all be among a command's clues."""

    __tablename__ = "task_clues"
    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    task_id: Mapped[int] = mapped_column(ForeignKey("tasks.id"), index=True)
    phrase: Mapped[str] = mapped_column(String(TEXT_CHARS))
    word_count: Mapped[int] = mapped_column(Integer)


class ClueWord(Base):
    """The words of a clue, indexed by word: the lookup of retrieval's first step."""

    __tablename__ = "clue_words"
    clue_id: Mapped[int] = mapped_column(ForeignKey("task_clues.id"), primary_key=True)
    word: Mapped[str] = mapped_column(String(TEXT_CHARS), primary_key=True)
    __table_args__ = (Index("ix_clue_words_word", "word", "clue_id"),)


class TestAction(Base):
    """Figure 4.18: a test action, the user intention it tests, and what the robot does."""

    __tablename__ = "test_actions"
    __test__ = False  # not a pytest class
    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    name: Mapped[str] = mapped_column(String(TEXT_CHARS), unique=True)
    intention: Mapped[str] = mapped_column(String(TEXT_CHARS))
    action: Mapped[str] = mapped_column(String(TEXT_CHARS))


class TaskTestAction(Base):
    """Figure 4.18's TaskIdx column as an m:n association (Figure 4.11's "task-test action")."""

    __tablename__ = "task_test_actions"
    task_id: Mapped[int] = mapped_column(ForeignKey("tasks.id"), primary_key=True)
    test_action_id: Mapped[int] = mapped_column(ForeignKey("test_actions.id"), primary_key=True)


TABLE_NAMES = frozenset(Base.metadata.tables)
