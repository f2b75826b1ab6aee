#!/usr/bin/python3
"""Lower the stored end-of-file of a killed tumble output to the address of its series/step chunk.

A SWMR writer does not rewrite the superblock at every flush: a SIGKILL can leave the superblock's
end-of-allocation before chunks that the flushed index already points at (seen in CI: "addr
overflow, addr = 426422, eoa = 426128"). This makes that state on purpose, so that cli_kill.sh
tests it every run instead of by chance. usage: h5_lower_eoa.py FILE.h5 (a killed SWMR output)

Superblock version 2/3 with 8-byte offsets: signature (8), version, sizes of offsets and lengths,
flags, base address (8), extension (8), end-of-file (8, at 28), root (8), checksum (4, at 44):
Jenkins' lookup3 hash of the first 44 bytes, as HDF5's H5_checksum_lookup3."""
import sys

import h5py

M = 0xFFFFFFFF


def rot(x, k):
    return ((x << k) | (x >> (32 - k))) & M


def lookup3(data, initval=0):
    n = len(data)
    a = b = c = (0xDEADBEEF + n + initval) & M
    i = 0

    def word(j):
        return int.from_bytes(data[j : j + 4].ljust(4, b"\0"), "little")

    while n > 12:
        a, b, c = (a + word(i)) & M, (b + word(i + 4)) & M, (c + word(i + 8)) & M
        a = (a - c) & M; a ^= rot(c, 4); c = (c + b) & M
        b = (b - a) & M; b ^= rot(a, 6); a = (a + c) & M
        c = (c - b) & M; c ^= rot(b, 8); b = (b + a) & M
        a = (a - c) & M; a ^= rot(c, 16); c = (c + b) & M
        b = (b - a) & M; b ^= rot(a, 19); a = (a + c) & M
        c = (c - b) & M; c ^= rot(b, 4); b = (b + a) & M
        i += 12
        n -= 12
    if n == 0:
        return c
    tail = data[i:].ljust(12, b"\0")
    data, i = tail, 0
    a, b, c = (a + word(0)) & M, (b + word(4)) & M, (c + word(8)) & M
    c ^= b; c = (c - rot(b, 14)) & M
    a ^= c; a = (a - rot(c, 11)) & M
    b ^= a; b = (b - rot(a, 25)) & M
    c ^= b; c = (c - rot(b, 16)) & M
    a ^= c; a = (a - rot(c, 4)) & M
    b ^= a; b = (b - rot(a, 14)) & M
    c ^= b; c = (c - rot(b, 24)) & M
    return c


def main():
    path = sys.argv[1]
    with open(path, "rb") as f:
        sb = bytearray(f.read(48))
    assert sb[:8] == b"\x89HDF\r\n\x1a\n" and sb[8] in (2, 3) and sb[9] == 8, "not a v2/v3 superblock"
    assert lookup3(bytes(sb[:44])) == int.from_bytes(sb[44:48], "little"), "superblock checksum"
    with h5py.File(path, "r", libver="latest", swmr=True) as g:
        d = g["series/step"]
        eoa = d.id.get_chunk_info(d.id.get_num_chunks() - 1).byte_offset
    old = int.from_bytes(sb[28:36], "little")
    if old <= eoa:
        # the kill itself left the state this script makes (stop 24's CI: the traceback of an
        # assert here): the stored end-of-file already lies at or before the last chunk
        print("stored end-of-file %d already at or before the series/step chunk at %d: left as it is"
              % (old, eoa))
        return
    sb[28:36] = eoa.to_bytes(8, "little")
    sb[44:48] = lookup3(bytes(sb[:44])).to_bytes(4, "little")
    with open(path, "r+b") as f:
        f.write(sb)
    print("stored end-of-file lowered from %d to %d (the series/step chunk)" % (old, eoa))


if __name__ == "__main__":
    main()
