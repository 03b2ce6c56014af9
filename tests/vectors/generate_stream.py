#!/usr/bin/env python3
"""Composes tests/vectors/stream.tsv. Frames come from the lead's vector files (named S<seq>, C<seq>,
I<seq>, E<seq>) or from generate.py's encoder; EXPECTED VALUES ARE WRITTEN BY HAND per row, from
docs/protocol.md. The few claims that rest on arithmetic (a CRC that does not match, a COBS walk)
are checked below with generate.py's crc16 and a small COBS walk, and the script stops if one fails."""
import struct, sys
import os
HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import generate as g

def load(name):
    rows = [l.rstrip('\n').split('\t') for l in open(os.path.join(HERE, name)) if not l.startswith('#') and l.strip()]
    return [dict(zip(rows[0], r)) for r in rows[1:]]

F = {}
for fam, pre in [('sample.tsv', 'S'), ('compact.tsv', 'C'), ('info.tsv', 'I'), ('event.tsv', 'E')]:
    for r in load(fam):
        F[pre + r['seq']] = bytes.fromhex(r['wire_hex'])

IDENT = [16384, 0, 0, 0, 16384, 0, 0, 0, 16384]
def sample(seq, t, status=0, ranges=0x0A):
    return g.wire(g.SAMPLE, seq, t, struct.pack('<9h3h3hBB', *IDENT, 0, 0, 0, 0, 0, 4096, status, ranges))
def raw_wire(version, ftype, seq, t, payload):
    body = struct.pack('<BBHI', version, ftype, seq, t) + payload
    return g.cobs(body + struct.pack('<H', g.crc16(body))) + b'\x00'

def walk(seg):
    """COBS walk of one segment: the decoded bytes, or None if a code byte points past the end."""
    out, i = bytearray(), 0
    while i < len(seg):
        c = seg[i]; i += 1
        if i + c - 1 > len(seg): return None
        out += seg[i:i + c - 1]; i += c - 1
        if c != 0xFF and i < len(seg): out.append(0)
    return bytes(out)

def crc_fails(seg):
    d = walk(seg)
    assert d is not None and len(d) >= 10, (seg.hex(), d)
    return g.crc16(d[:-2]) != struct.unpack('<H', d[-2:])[0]

def nodelim(w):
    assert w[-1] == 0
    return w[:-1]

S0, S1, S2 = F['S0'], F['S1'], F['S2']
S3, S4 = sample(3, 30000), sample(4, 40000)

# claims the hand-written expectations below rest on
assert walk(nodelim(S1)[38:]) is None                        # tail from a data byte 10: needs 15 bytes, 4 left
assert len(walk(nodelim(S1)[37:])) == 5                      # tail from code 06: 5 bytes, short
assert crc_fails(nodelim(S1)[28:])                           # tail from code 04: 14 bytes, CRC mismatch
assert crc_fails(S1[:21]) and crc_fails(S1[21:43])           # S1 split by an inserted 00 after byte 20
assert crc_fails(S1[:5] + S1[6:43])                           # S1 without byte 5 (0x10, time): still COBS, CRC fails
assert walk(S1[:37] + S1[38:43]) is None                     # S1 without code byte 37
assert crc_fails(nodelim(F['C0']) + nodelim(F['C41']))       # two compact frames glued by a lost delimiter
assert len(nodelim(F['C0']) + nodelim(F['C41'])) == 54
assert crc_fails(bytes([1]) * 65) and len(walk(bytes([1]) * 65)) == 64
assert crc_fails(bytes([0x41]) + bytes([0x55]) * 64)
assert crc_fails(S1[:20])                                    # first 20 bytes of S1, ended by a boot 00
assert len(nodelim(S1) + nodelim(S2)) == 86
S1_crc = S1[:5] + bytes([0x11]) + S1[6:]                     # time byte 10 -> 11: one bit
assert crc_fails(nodelim(S1_crc))
S1_cobs = S1[:37] + bytes([0x07]) + S1[38:]                  # last code 06 -> 07: points past the end
assert walk(nodelim(S1_cobs)) is None
T9 = raw_wire(1, 9, 0, 0, bytes(5))
T9_64 = raw_wire(1, 9, 0, 0, bytes(range(1, 55)))            # 8 + 54 + 2 = 64 decoded bytes
T9_65 = raw_wire(1, 9, 0, 0, bytes(range(1, 56)))            # 65 decoded bytes
assert len(nodelim(T9_64)) == 65 and len(nodelim(T9_65)) == 66
V2 = raw_wire(2, g.SAMPLE, 1, 10000, bytes.fromhex('0040') + bytes(30))
V0 = raw_wire(0, g.SAMPLE, 1, 10000, bytes(32))
SHORT9 = g.cobs(bytes.fromhex('0102000000000000ff')) + b'\x00'  # 9 decoded bytes
assert len(walk(nodelim(SHORT9))) == 9
L31 = raw_wire(1, g.SAMPLE, 1, 10000, bytes(31))
L33 = raw_wire(1, g.SAMPLE, 1, 10000, bytes(33))
LC32 = raw_wire(1, g.COMPACT, 1, 10000, struct.pack('<9h3h3hBB', *IDENT, 0, 0, 0, 0, 0, 4096, 0, 10))
LE6 = raw_wire(1, g.EVENT, 1, 0, bytes([1, 1, 0, 0, 0, 0]))
LI9 = raw_wire(1, g.INFO, 1, 0, bytes(9))                     # info shorter than its fixed part
LIN = raw_wire(1, g.INFO, 1, 0, bytes([0, 1, 0, 4, 100, 0, 0xe8, 3, 8, 5]) + b'abcd')   # name_len 5, 4 bytes
LIN2 = raw_wire(1, g.INFO, 1, 0, bytes([0, 1, 0, 4, 100, 0, 0xe8, 3, 8, 3]) + b'abcd')  # name_len 3, 4 bytes
LI35 = raw_wire(1, g.INFO, 1, 0, bytes([0, 1, 0, 4, 100, 0, 0xe8, 3, 8, 35]) + b'y' * 35)
assert len(walk(nodelim(LI35))) == 55
EK9 = raw_wire(1, g.EVENT, 5, 9000000, bytes([9, 7, 0, 0, 0]))
SRES = sample(1, 10000, status=0xE3, ranges=0xFA)
S32768, S32769 = sample(32768, 327680000), sample(32769, 327690000)
I_1 = F['I1']; I_3 = F['I3']

KEYS = ['lost', 'restarts', 'oversize', 'cobs', 'short', 'crc', 'version', 'unknown_type', 'length']
ROWS = []
def row(pieces, delivered, why, **counts):
    for k in counts: assert k in KEYS, k
    c = {k: counts.get(k, 0) for k in KEYS}
    resyncs = sum(c[k] for k in KEYS[2:])
    wire = b''.join(pieces)
    ROWS.append([wire.hex() if wire else '-', delivered or '-'] + [str(c[k]) for k in KEYS[:2]] +
                [str(c[k]) for k in KEYS[2:]] + [str(resyncs), why])

# --- framing
row([], '', 'no bytes: nothing delivered, nothing counted')
row([b'\x00\x00\x00'], '', 'only delimiters: empty segments count as nothing (not a resync)')
row([S0], '2:0', 'S0 (sample.tsv seq 0) alone: the first frame of a counter is neither lost nor a restart')
row([b'\x00', F['I0'], F['E0'], S0, S1, S2], '1:0,4:0,2:0,2:1,2:2', 'boot: the extra 00, info, boot event, samples 0 1 2 in order')
row([S0, b'\x00\x00', S1, b'\x00', S2], '2:0,2:1,2:2', 'extra delimiters between frames are empty segments: ignored')
row([S0, nodelim(S1)], '2:0', 'S1 still waits for its delimiter when the input ends: neither delivered nor counted')
row([S0, S1, F['I1'], S2, F['E1'], F['I3'], S3], '2:0,2:1,1:1,2:2,4:1,1:3,2:3',
    'the three counters are independent: info seq 1 then 3 loses 1 info frame; samples 0-3 and the event lose nothing', lost=1)
# --- sequence numbers
row([S1, S4], '2:1,2:4', 'sample seq 1 then 4: d = 3, so 2 samples were lost; the frame is still delivered', lost=2)
row([S2, S0], '2:2,2:0', 'sample seq 2 then 0: d = 65534 > 32768 is a restart, delivered, counting continues from 0', restarts=1)
row([S1, S1], '2:1,2:1', 'a duplicated frame (d = 0) counts a restart and is delivered again', restarts=1)
row([F['S65535'], S0], '2:65535,2:0', 'seq wraps 65535 -> 0: d = 1, in order')
row([F['S65535'], S1], '2:65535,2:1', 'seq 65535 -> 1 across the wrap: d = 2, one lost', lost=1)
row([S0, S32768], '2:0,2:32768', 'd = 32768 is the largest gap still counted as loss: 32767 lost', lost=32767)
row([S0, S32769], '2:0,2:32769', 'd = 32769 is beyond half the range: a restart, not a loss', restarts=1)
row([F['S65535'], F['C0'], S1], '2:65535,3:0,2:1', 'sample and compact share the sample counter: 65535 (sample), 0 (compact), 1 (sample) are in order')
row([F['C0'], F['C9'], F['C41']], '3:0,3:9,3:41', 'compact seq 0 -> 9 -> 41: 8 then 31 lost', lost=39)
row([S0, S1, S2, b'\x00', F['I0'], F['E0'], S0, S1], '2:0,2:1,2:2,1:0,4:0,2:0,2:1',
    'a device reboot: the sample counter restarts (2 -> 0); info and event were not seen before, so no restart for them', restarts=1)
row([b'\x00', F['I0'], F['E0'], S0, b'\x00', F['I0'], F['E0'], S0], '1:0,4:0,2:0,1:0,4:0,2:0',
    'two boots in a row: info, event and sample counters each see seq 0 again (d = 0): three restarts', restarts=3)
# --- rejections, in the order of docs/protocol.md
row([b'\xde\xad\xbe\xef\x00', S0], '2:0', 'garbage dead beef: code de points past the end of the 4-byte segment: cobs', cobs=1)
row([b'\xff\x00', S0], '2:0', 'a lone ff code byte needs 254 data bytes: cobs', cobs=1)
row([b'\x01\x00', S0], '2:0', 'a lone 01 code byte is valid COBS for no bytes: short (0 < 10)', short=1)
row([SHORT9, S0], '2:0', 'a COBS segment decoding to 9 bytes (a header and one byte): short', short=1)
row([S0, S1_crc, S2], '2:0,2:2', 'S1 with one bit flipped (time byte 10 -> 11): crc; S1 is missing so S2 counts 1 lost', crc=1, lost=1)
row([S0, S1_cobs, S2], '2:0,2:2', 'S1 with its last code byte 06 -> 07, pointing past the end: cobs; 1 sample lost', cobs=1, lost=1)
row([bytes([0x55]) * 100 + b'\x00', S0], '2:0', 'an oversized run of 100 bytes is one oversize segment; S0 after it decodes', oversize=1)
row([bytes([0x01]) * 66 + b'\x00', S0], '2:0', '66 bytes of 01 would be valid COBS (65 zeros) but exceed 65 encoded bytes: oversize, checked before COBS', oversize=1)
row([bytes([0x01]) * 65 + b'\x00', S0], '2:0', '65 bytes of 01 are not oversize: they decode to 64 zeros, whose CRC does not match: crc', crc=1)
row([bytes([0x41]) + bytes([0x55]) * 64 + b'\x00', S0], '2:0', 'a 65-byte segment of one full-length block decodes to 64 bytes: crc, not oversize', crc=1)
row([bytes(range(1, 256)) * 4 + b'\x00', S1], '2:1', '1020 non-zero bytes with no delimiter: one oversize, however long', oversize=1)
def bad_crc(w):
    """The same frame with its CRC's first byte xored: only the CRC is wrong."""
    d = bytearray(walk(nodelim(w)))
    d[-2] ^= 0x5A
    return g.cobs(bytes(d)) + b'\x00'
V2_BADCRC = bad_crc(V2)
V2_T9 = raw_wire(2, 9, 1, 10000, bytes(5))
T9_BADCRC = bad_crc(T9)
L31_BADCRC = bad_crc(L31)
assert crc_fails(nodelim(V2_BADCRC)) and crc_fails(nodelim(T9_BADCRC)) and crc_fails(nodelim(L31_BADCRC))
row([V2_BADCRC, S2], '2:2', 'version 2 and a wrong CRC: crc, because the CRC is checked before the version', crc=1)
row([V2_T9, S2], '2:2', 'version 2 and type 9: version, because the version is checked before the type', version=1)
row([T9_BADCRC, S2], '2:2', 'type 9 and a wrong CRC: crc, checked before the type', crc=1)
row([L31_BADCRC, S2], '2:2', 'a 31-byte sample payload and a wrong CRC: crc, checked before the length', crc=1)
row([V2, S2], '2:2', 'version 2 with a correct CRC: version; the sample counter does not see it', version=1)
row([V0], '', 'version 0 with a correct CRC: version', version=1)
row([S0, T9, S1], '2:0,2:1', 'type 9 with a correct CRC: unknown_type, and it takes no sequence number of the known counters', unknown_type=1)
row([T9_64, S0], '2:0', 'type 9 with a 54-byte payload: 64 decoded and 65 encoded bytes, the largest accepted segment: unknown_type', unknown_type=1)
row([T9_65, S0], '2:0', 'type 9 with a 55-byte payload: 66 encoded bytes: oversize', oversize=1)
row([L31, S2], '2:2', 'a sample with a 31-byte payload: length', length=1)
row([L33, S2], '2:2', 'a sample with a 33-byte payload: length', length=1)
row([LC32, S2], '2:2', 'a compact frame with a sample-sized 32-byte payload: length', length=1)
row([LE6], '', 'an event with a 6-byte payload: length', length=1)
row([LI9], '', 'an info frame of 9 payload bytes, shorter than its fixed 10: length', length=1)
row([LIN], '', 'info name_len 5 with 4 name bytes: length', length=1)
row([LIN2], '', 'info name_len 3 with 4 name bytes: length', length=1)
row([LI35], '', 'info name_len 35 with 35 name bytes (55 decoded bytes fit the buffer): length, the name is at most 34', length=1)
row([F['I2'], F['I4']], '1:2,1:4', 'the longest name (34 bytes) and a UTF-8 name are delivered; info seq 2 -> 4 loses 1', lost=1)
row([EK9], '4:5', 'an event of unknown kind 9 is delivered: the kind is not checked')
row([SRES], '2:1', 'reserved status bits 5-7 and ranges bits 4-7 set: delivered (I8: ignored on receipt)')
# --- damage on the link, and attaching mid-frame
row([nodelim(S1)[38:] + b'\x00', S2], '2:2', 'attached mid-frame, at S1 data byte 10: as a code byte it points past the end: cobs', cobs=1)
row([nodelim(S1)[37:] + b'\x00', S2], '2:2', 'attached mid-frame, at S1 code byte 06: decodes to 5 bytes: short', short=1)
row([nodelim(S1)[28:] + b'\x00', S2], '2:2', 'attached mid-frame, at S1 code byte 04: decodes to 14 bytes with a wrong CRC: crc', crc=1)
row([S0, nodelim(S1), S2, S3], '2:0,2:3', 'S1 lost its delimiter: S1+S2 is one 86-byte segment, oversize; S2 is the frame after the lost delimiter (I4); 2 lost', oversize=1, lost=2)
row([F['C0'][:-1], F['C41'], F['C9']], '3:9', 'C0 lost its delimiter: C0+C41 is 54 bytes of valid COBS whose CRC fails: crc; C9 is the first seen', crc=1)
row([S0, S1[:21], b'\x00', S1[21:], S2], '2:0,2:2', 'a 00 the link invented inside S1 splits it into two segments, both with a wrong CRC: two crc; 1 lost', crc=2, lost=1)
row([S0, S1[:5] + S1[6:], S2], '2:0,2:2', 'a byte dropped from S1 (the time byte 10): still valid COBS, 41 bytes, CRC fails; 1 lost', crc=1, lost=1)
row([S0, S1[:37] + S1[38:], S2], '2:0,2:2', 'the code byte 06 dropped from S1: data byte 10 becomes a code that points past the end: cobs; 1 lost', cobs=1, lost=1)
row([S0, S1[:20], b'\x00', F['I0'], F['E0'], S0], '2:0,1:0,4:0,2:0',
    'a device reset cut S1 after 20 bytes; the boot 00 ends it (crc), so the new stream decodes; sample 0 -> 0 is a restart', crc=1, restarts=1)
row([b'\x00\x11\x00\x22\x33\x00', S0, b'\x05\x00', S1], '2:0,2:1', 'random short garbage between frames: 11 cobs (code 17 past the end), 2233 cobs, 05 cobs', cobs=3)

HEADER = ['wire_hex', 'delivered', 'lost', 'restarts', 'oversize', 'cobs', 'short', 'crc', 'version', 'unknown_type', 'length', 'resyncs', 'why']
with open(os.path.join(HERE, 'stream.tsv'), 'w', encoding='utf-8', newline='\n') as f:
    f.write('# Streams of frames, garbage and damage for the decoder, with the frames it must deliver (type:seq) and its counts.\n')
    f.write('# Hand-reasoned from docs/protocol.md. Frames are named by family and seq: S = sample.tsv, C = compact.tsv,\n')
    f.write('# I = info.tsv, E = event.tsv; other frames were encoded per docs/protocol.md. resyncs = the sum of the reasons.\n')
    f.write('\t'.join(HEADER) + '\n')
    for r in ROWS:
        assert '\t' not in r[-1]
        f.write('\t'.join(r) + '\n')
print(len(ROWS), 'rows')
