#!/usr/bin/env python3
"""Independent Python implementation of the lcsn PRNG (docs/model.md, "PRNG and seeding").

Writes prng.json: the golden vectors that the C++ reference and every shader dialect must reproduce
bit for bit. Run it to regenerate; tests/unit/test_prng.cpp checks the C++ side against the file.
"""
import json
import os

M = 0xFFFFFFFF


def hash_u32(x):
    x &= M
    x ^= x >> 16
    x = (x * 0x7FEB352D) & M
    x ^= x >> 15
    x = (x * 0x846CA68B) & M
    x ^= x >> 16
    return x


def cell_seed(x, y, layer_seed):
    return hash_u32((((x & M) * 0x9E3779B9) & M) ^ (((y & M) * 0x85EBCA6B) & M) ^ layer_seed)


def layer_seed(texture_seed, index, seed):
    return hash_u32(hash_u32(texture_seed ^ 0x85EBCA6B) ^ ((index * 0x27D4EB2F) & M) ^ hash_u32(seed))


def rng_next(state):
    state = (state * 747796405 + 2891336453) & M
    return state, state ^ (state >> 16)


def main():
    hashes = [[x, hash_u32(x)] for x in [0, 1, 2, 3, 0x7FFFFFFF, 0x80000000, 0xFFFFFFFF, 123456789, 0xDEADBEEF]]
    cells = []
    for (x, y, s) in [(0, 0, 0), (1, 0, 0), (0, 1, 0), (-1, -1, 7), (1000000, -1000000, 42),
                      (2147483647, -2147483648, 0xFFFFFFFF), (65536, 0, 1), (0, 65536, 1), (12345, 67890, 2024)]:
        seed = cell_seed(x, y, s)
        st = seed
        words = []
        for _ in range(8):
            st, w = rng_next(st)
            words.append(w)
        cells.append({"x": x, "y": y, "layer_seed": s, "seed": seed, "words": words,
                      "u01": [(w >> 8) / 16777216.0 for w in words],
                      "index10": [((w >> 16) * 10) >> 16 for w in words]})
    layers = [[t, i, s, layer_seed(t, i, s)] for (t, i, s) in [(1, 0, 0), (1, 1, 0), (2, 0, 0), (1, 0, 5), (0xFFFFFFFF, 15, 0xFFFFFFFF)]]
    out = {"hash_u32": hashes, "cells": cells, "layer_seed": layers}
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "prng.json")
    with open(path, "w") as f:
        json.dump(out, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
