"""Words for numbers in the messages and tables a person reads."""

from __future__ import annotations


def plural(n, word, words=None):
    """``1 iteration``, ``2 iterations``; ``words`` the plural when it is not word + s."""
    return f"{n} {word if n == 1 else (words or word + 's')}"


def names(items, limit=8):
    """Point names for a message: ``'1', '2' and '3'``; beyond ``limit``, the first ones
    and how many more."""
    quoted = [repr(str(i)) for i in items]
    if len(quoted) > limit:
        return ", ".join(quoted[:limit]) + f" and {len(quoted) - limit} more"
    if len(quoted) < 2:
        return "".join(quoted)
    return ", ".join(quoted[:-1]) + " and " + quoted[-1]
