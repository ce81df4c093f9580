"""The Test Action Bank's database: the bank (``action_bank``), its schema, the seed of the
thesis's trees, retrieval, input checks and the frozen records it returns."""

from tab.bank.action_bank import TestActionBank
from tab.bank.records import Retrieval, TaskInfo, TestActionInfo

__all__ = ["Retrieval", "TaskInfo", "TestActionBank", "TestActionInfo"]
