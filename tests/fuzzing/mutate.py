"""Generic mutators: bytes (flips, cuts, garbage, other encodings) and JSON trees (hostile values,
deleted, duplicated and swapped entries, nesting past any limit, integers past int()'s)."""
from __future__ import annotations

import copy
import json
import math
import random
import re

# values that broke, or could break, a reader somewhere
HOSTILE = [None, True, False, 0, -1, 1, 2**31, -(2**63), 10**12, 10**400, 1e308, -1e308, 1e-320, 1e160,
           math.nan, math.inf, -math.inf, "", " x ", "\ud800", "\udfff tail", "../../outside", "/absolute",
           "C:\\drive", "x" * 10_000, [], {}, [1, 2], [0, 10**12], {"a": 1}, [[[[[[1]]]]]]]
GARBAGE = [b"\xff", b"\x00", b"\xc3", b"\xed\xa0\x80", b"\xef\xbb\xbf", b"{", b"}", b"[", b"]", b'"', b"\\",
           b",", b":", b"-", b"e", b"9" * 400, "\u2028".encode()]
_SPLICE = "\x00splice{}"  # a string the dumped text replaces with raw JSON text


def mutate_bytes(rng: random.Random, data: bytes) -> bytes:
    """One byte-level edit of `data`."""
    data = bytearray(data)
    at = rng.randrange(len(data) + 1)
    kind = rng.choice(["flip", "delete", "insert", "truncate", "utf16", "utf32", "bom", "crlf"])
    if kind == "flip" and at < len(data):
        data[at] ^= 1 << rng.randrange(8)
    elif kind == "delete":
        del data[at:at + rng.randint(1, 16)]
    elif kind == "insert":
        data[at:at] = rng.choice(GARBAGE) if rng.random() < 0.7 else bytes(rng.randrange(256) for _ in range(rng.randint(1, 8)))
    elif kind == "truncate":
        del data[at:]
    elif kind in ("utf16", "utf32"):
        return bytes(data).decode("utf-8", "replace").encode(kind.replace("utf", "utf-"))
    elif kind == "bom":
        return b"\xef\xbb\xbf" + bytes(data)
    elif kind == "crlf":
        return bytes(data).replace(b"\n", b"\r\n")
    return bytes(data)


def _nodes(tree) -> list[tuple[object, object]]:
    """(container, key or index) of every value inside `tree`, walked without recursion."""
    found, stack = [], [tree]
    while stack:
        node = stack.pop()
        items = node.items() if isinstance(node, dict) else enumerate(node) if isinstance(node, list) else ()
        for key, value in items:
            found.append((node, key))
            stack.append(value)
    return found


def _hostile(rng: random.Random):
    """A copy of one of HOSTILE: the tree's later edits must not change the list (they did: from
    case 106 on, `fuzz.py files` cases depended on the cases before, and case 5,746 looped in `_nodes`)."""
    return copy.deepcopy(rng.choice(HOSTILE))


def _perturbed(rng: random.Random, value):
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return _hostile(rng)
    step = rng.choice([1, 2, 10, 100, 1000, 10**6, 10**12])
    return rng.choice([value + step, value - step, -value, value * step, value + 0.5, 0])


def mutate_tree(rng: random.Random, tree, edits: int | None = None) -> str:
    """The JSON text of `tree` (a deep copy is edited) after 1-3 random edits of its values."""
    tree = json.loads(json.dumps(tree))
    splices: list[str] = []
    for _ in range(edits or rng.randint(1, 3)):
        nodes = _nodes(tree)
        if not nodes:
            break
        node, key = rng.choice(nodes)
        kind = rng.choice(["hostile", "hostile", "perturb", "perturb", "delete", "duplicate", "unknown key",
                           "swap", "deep", "digits"])
        if kind == "hostile":
            node[key] = _hostile(rng)
        elif kind == "perturb":
            node[key] = _perturbed(rng, node[key])
        elif kind == "delete":
            del node[key]
        elif kind == "duplicate" and isinstance(node, list):
            node.insert(key, json.loads(json.dumps(node[key])))
        elif kind == "unknown key" and isinstance(node, dict):
            node[rng.choice(["extra", "\ud800", "", "timestamp", "type"])] = _hostile(rng)
        elif kind == "swap":
            other, other_key = rng.choice(nodes)
            node[key], other[other_key] = other[other_key], node[key]
        elif kind in ("deep", "digits"):
            depth = rng.choice([65, 990, 1000, 100_000])
            raw = "[" * depth + "]" * depth if kind == "deep" else "9" * rng.choice([101, 4300, 5000])
            node[key] = _SPLICE.format(len(splices))
            splices.append(raw)
    text = json.dumps(tree, allow_nan=True)
    for i, raw in enumerate(splices):
        text = text.replace(json.dumps(_SPLICE.format(i)), raw)
    return text


_NUMBER = re.compile(rb"-?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?")


def mutate_number(rng: random.Random, data: bytes) -> bytes:
    """`data` with one of its numbers replaced by a huge, tiny, non-finite or many-digit one."""
    numbers = list(_NUMBER.finditer(data))
    if not numbers:
        return data
    match = rng.choice(numbers)
    new = rng.choice([b"9" * rng.choice([20, 400, 5000]), b"1e160", b"-1e300", b"1e309", b"nan", b"-inf",
                      b"0", b"-1", b"1" * 20_000 + b"x", b"4294967296", b"0" * 5000 + b"7"])
    return data[:match.start()] + new + data[match.end():]
