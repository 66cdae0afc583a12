#!/usr/bin/env python3
"""Independent reference for the worked examples of docs/mcu-protocol.md.

Builds every example frame from the spec with Python's struct module (not from the C++ code),
so the C++ golden tests compare two implementations. Run: python3 golden_frames.py
"""
import struct


def crc16_ccitt_false(data: bytes) -> int:
    crc = 0xFFFF
    for b in data:
        crc ^= b << 8
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1021) & 0xFFFF if crc & 0x8000 else (crc << 1) & 0xFFFF
    return crc


def cobs(data: bytes) -> bytes:
    out, block = bytearray(), bytearray()
    for b in data:
        if b == 0:
            out += bytes([len(block) + 1]) + block
            block = bytearray()
        else:
            block.append(b)
            if len(block) == 254:
                out += bytes([255]) + block
                block = bytearray()
    out += bytes([len(block) + 1]) + block
    return bytes(out)


def frame(msg_type: int, seq: int, payload: bytes) -> bytes:
    packet = bytes([1, msg_type, seq]) + payload
    packet += struct.pack("<H", crc16_ccitt_false(packet))
    return cobs(packet) + b"\x00"


EXAMPLES = [
    ("heartbeat host, seq 0, time 1000 ms", 0x04, 0, struct.pack("<I", 1000)),
    ("wheel speeds seq 1: +1, -1, +1, -1 rad/s", 0x01, 1, struct.pack("<4h", 1000, -1000, 1000, -1000)),
    ("joint targets seq 2: UAS pose", 0x02, 2,
     struct.pack("<8h", 15708, 0, -15708, 0, 15708, 0, -15708, 0)),
    ("morph command seq 3: id 1 -> UAS", 0x03, 3, bytes([1, 1])),
    ("morph ack seq 10: id 1 accepted", 0x81, 10, bytes([1, 0])),
    ("morph done seq 11: id 1 completed, UAS", 0x82, 11, bytes([1, 0, 1])),
    ("status seq 12", 0x83, 12,
     struct.pack("<I8h4iHhHBBBH", 123456, 15708, 0, -15708, 0, 15708, 0, -15708, 0,
                 4096, -4096, 100000, -1, 22200, 150, 0x0001, 1, 0, 1, 0)),
]

if __name__ == "__main__":
    print("CRC-16/CCITT-FALSE check('123456789') = 0x%04X" % crc16_ccitt_false(b"123456789"))
    for name, t, s, p in EXAMPLES:
        print(name)
        print("  payload:", p.hex(" "))
        print("  frame:  ", frame(t, s, p).hex(" "))
