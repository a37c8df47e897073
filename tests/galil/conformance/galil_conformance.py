#!/usr/bin/env python3
"""Independent conformance client for a Galil DMC-4040 (the galil-emu emulator or, later, a
real controller), written from the protocol brief shared/research/galil.md alone (§1-§3
framing, numbers and the data record; §6 the 30 conformance cases), Python 3 standard
library only, so that this client and the C++ emulator cannot share one parsing mistake.

    galil_conformance.py --emu PATH [--case N ...] [--verbose]
    galil_conformance.py --connect HOST:PORT [--udp-port P] [--case N ...] [--verbose]

With --emu every case gets its own freshly started emulator (`--listen 127.0.0.1:0`, the
port read from its "galil-emu listening on 127.0.0.1:<port>" line), so cases cannot disturb
each other; the emulator is stopped with SIGTERM afterwards. With --connect the cases run one
after the other against the controller given, and the emulator-only cases (those that use
galil-emu's hooks or policies) are skipped and listed as such. The motion cases command
SH/CM/CD/DP: against real hardware run this only with the amplifiers disabled.

Output: one line per case, `case N ok`, `case N FAILED: <why, with the bytes>` or
`case N skipped: <why>`; exit status 0 only if no case failed.

Cases 1-30 are §6 of the brief (same numbers). Cases 31 and 32 are the link-loss safety cases
(the emulator's #KWATCH watchdog): 31 cuts the streaming socket with a TCP reset, 32 keeps it
open and stops streaming (contour buffer starvation). Case 33 checks the request side of the
framing (§1.2: split, pipelined and CR LF-terminated commands).
"""

import argparse
import os
import re
import select
import signal
import socket
import struct
import subprocess
import sys
import tempfile
import threading
import time
import traceback

RECORD_SIZE = 226            # §3: 4 + 52 + 26 + 4*36 for a DMC-4040
QR_SIZE = RECORD_SIZE + 1    # §1/§2.6: the record plus one ':'
CM_EMPTY = 511               # §2.5: free contour slots of an empty buffer
AXES = 'ABCD'


# ---------------------------------------------------------------------------------------
# Errors
# ---------------------------------------------------------------------------------------

class CaseFailure(Exception):
    """A conformance assertion failed; the message names the bytes."""


class CaseSkipped(Exception):
    """The case cannot run in this configuration."""


class ReplyTimeout(CaseFailure):
    pass


class ConnectionClosedError(CaseFailure):
    pass


def check(cond, msg):
    if not cond:
        raise CaseFailure(msg)


def show(b):
    """Bytes as a Python literal (truncated if long)."""
    if isinstance(b, (bytes, bytearray)):
        b = bytes(b)
        if len(b) > 300:
            return repr(b[:300]) + '...(%d bytes)' % len(b)
        return repr(b)
    return repr(b)


def hexdump(b, start=0, end=None):
    return bytes(b[start:end]).hex(' ')


# ---------------------------------------------------------------------------------------
# The data record (§3), little-endian
# ---------------------------------------------------------------------------------------

class AxisBlock:
    # +0 UW status, +2 UB switches, +3 UB stop code, +4 SL reference, +8 SL motor position,
    # +12 SL position error, +16 SL aux position, +20 SL velocity, +24 SL torque,
    # +28 SW analog, +30 UB hall, +31 UB reserved, +32 SL ZA
    FMT = '<HBBllllllhBBl'
    assert struct.calcsize(FMT) == 36

    def __init__(self, data, offset):
        (self.status, self.switches, self.stop_code, self.ref, self.pos, self.err, self.aux,
         self.vel, self.torque, self.analog, self.hall, self.reserved,
         self.za) = struct.unpack_from(self.FMT, data, offset)
        self.offset = offset

    @property
    def motor_off(self):
        return bool(self.status & 0x0001)

    @property
    def contour(self):
        return bool(self.status & 0x0040)

    def __repr__(self):
        return ('Axis@%d(status=0x%04x sc=%d ref=%d pos=%d err=%d aux=%d an=%d)'
                % (self.offset, self.status, self.stop_code, self.ref, self.pos, self.err,
                   self.aux, self.analog))


class Record:
    def __init__(self, data):
        data = bytes(data)
        if len(data) != RECORD_SIZE:
            raise CaseFailure('record of %d bytes, expected %d: %s'
                              % (len(data), RECORD_SIZE, show(data)))
        self.raw = data
        self.header0, self.header1, self.size, self.sample = struct.unpack_from('<BBHH', data, 0)
        self.inputs = data[6:16]
        self.outputs = data[16:26]
        self.handles = data[42:50]
        self.error_code = data[50]
        self.thread_status = data[51]
        self.amp_status, self.contour_segments = struct.unpack_from('<LL', data, 52)
        (self.contour_free,) = struct.unpack_from('<H', data, 60)
        self.s_plane = struct.unpack_from('<HHlH', data, 62)
        self.t_plane = struct.unpack_from('<HHlH', data, 72)
        self.axes = [AxisBlock(data, 82 + 36 * i) for i in range(4)]

    def input_bit(self, n):
        """@IN[n], n >= 1: bank (n-1)//8 at byte 6+bank, bit (n-1)%8."""
        return (self.inputs[(n - 1) // 8] >> ((n - 1) % 8)) & 1

    def refs(self):
        return [a.ref for a in self.axes]

    def positions(self):
        return [a.pos for a in self.axes]


def sample_diff(a, b):
    """b - a for the 16-bit wrapping sample number, in -32768..32767."""
    d = (b - a) & 0xFFFF
    return d - 0x10000 if d >= 0x8000 else d


# ---------------------------------------------------------------------------------------
# TCP command client (§1.2-§1.5)
# ---------------------------------------------------------------------------------------

class Galil:
    """One TCP handle. Text replies are parsed into units: a lone ':' (accepted), a lone '?'
    (rejected), or data ending in CR LF ':' (§1.3); bytes with the high bit set are
    unsolicited (CW 1, §1.6) and are set aside, never parsed as a reply. The binary QR reply
    is read by length only."""

    def __init__(self, host=None, port=None, timeout=2.0, sock=None):
        if sock is None:
            sock = socket.create_connection((host, port), timeout=timeout)
            sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
            sock.setsockopt(socket.SOL_SOCKET, socket.SO_KEEPALIVE, 1)
        self.sock = sock
        self.timeout = timeout
        self.raw = bytearray()          # received, not yet consumed
        self.text = bytearray()         # 7-bit bytes not yet parsed into units
        self.unsolicited = bytearray()  # high-bit bytes (CW 1)
        self.last_raw = bytearray()     # every byte received for the last transaction
        self.recv_calls = 0
        self.closed = False

    # -- low level ------------------------------------------------------------------------
    def send_raw(self, data):
        if isinstance(data, str):
            data = data.encode('latin-1')
        self.sock.sendall(data)

    def _recv(self, deadline, what):
        remaining = deadline - time.monotonic()
        if remaining <= 0:
            raise ReplyTimeout('timeout waiting for %s; bytes so far %s'
                               % (what, show(self.last_raw)))
        self.sock.settimeout(remaining)
        try:
            data = self.sock.recv(65536)
        except socket.timeout:
            raise ReplyTimeout('timeout waiting for %s; bytes so far %s'
                               % (what, show(self.last_raw)))
        except ConnectionResetError:
            raise ConnectionClosedError('connection reset waiting for %s; bytes so far %s'
                                        % (what, show(self.last_raw)))
        if not data:
            raise ConnectionClosedError('connection closed by peer waiting for %s; bytes so '
                                        'far %s' % (what, show(self.last_raw)))
        self.recv_calls += 1
        self.last_raw += data
        return data

    def _raw_to_text(self):
        for b in self.raw:
            if b & 0x80:
                self.unsolicited.append(b)
            else:
                self.text.append(b)
        del self.raw[:]

    def _take_unit(self):
        t = self.text
        if not t:
            return None
        if t[0] in b':?':
            unit = bytes(t[:1])
            del t[:1]
            return unit
        i = t.find(b'\r\n:')
        if i < 0:
            return None
        unit = bytes(t[:i + 3])
        del t[:i + 3]
        return unit

    def read_units(self, n, timeout=None, what='reply'):
        deadline = time.monotonic() + (timeout if timeout is not None else self.timeout)
        units = []
        while True:
            self._raw_to_text()
            while len(units) < n:
                u = self._take_unit()
                if u is None:
                    break
                units.append(u)
            if len(units) >= n:
                return units
            self.raw += self._recv(deadline, what)

    def read_exact(self, n, timeout=None, what='binary reply'):
        deadline = time.monotonic() + (timeout if timeout is not None else self.timeout)
        if self.text:
            raise CaseFailure('stray text before %s: %s' % (what, show(self.text)))
        while len(self.raw) < n:
            self.raw += self._recv(deadline, what)
        out = bytes(self.raw[:n])
        del self.raw[:n]
        return out

    def quiet(self, seconds=0.05):
        """Collect whatever arrives (unparsed, pending included) within `seconds`."""
        got = bytearray(self.raw) + self.text
        del self.raw[:]
        del self.text[:]
        deadline = time.monotonic() + seconds
        while True:
            remaining = deadline - time.monotonic()
            if remaining <= 0:
                return bytes(got)
            self.sock.settimeout(remaining)
            try:
                data = self.sock.recv(65536)
            except socket.timeout:
                return bytes(got)
            except ConnectionResetError:
                return bytes(got)
            if not data:
                return bytes(got)
            got += data

    def quiet_until_silent(self, silence=0.15, limit=2.0):
        got = bytearray()
        end = time.monotonic() + limit
        while time.monotonic() < end:
            chunk = self.quiet(silence)
            if not chunk:
                break
            got += chunk
        return bytes(got)

    # -- transactions ---------------------------------------------------------------------
    def transact(self, line, n=None, timeout=None):
        """Send `line` + CR, return the list of reply units (one per ';' sub-command)."""
        if isinstance(line, str):
            line = line.encode('latin-1')
        if n is None:
            n = line.count(b';') + 1
        self.last_raw = bytearray()
        self.send_raw(line + b'\r')
        return self.read_units(n, timeout, what='reply to %s' % show(line))

    def command(self, line, n=None, timeout=None):
        """The exact reply bytes (all units concatenated, unsolicited bytes removed)."""
        return b''.join(self.transact(line, n, timeout))

    def ask(self, line, timeout=None):
        """A one-command query; returns the data text (without CR LF ':')."""
        unit = self.transact(line, 1, timeout)[0]
        if unit == b'?':
            raise CaseFailure('%s rejected with ?; TC1 -> %s'
                              % (show(line), show(self.command('TC1'))))
        if unit == b':':
            return ''
        return unit[:-3].decode('latin-1')

    def expect(self, line, expected, timeout=None):
        got = self.command(line, timeout=timeout)
        if got != expected:
            extra = ''
            if got == b'?':
                extra = '; TC1 -> %s' % show(self.command('TC1'))
            raise CaseFailure('%s -> %s, expected %s%s' % (show(line), show(got),
                                                           show(expected), extra))
        return got

    def ok(self, line):
        """Every sub-command of `line` answered ':'."""
        n = line.count(';') + 1
        return self.expect(line, b':' * n)

    def mg(self, expr):
        return parse_number(self.ask('MG ' + expr), 'MG ' + expr)

    def tc1(self):
        return self.command('TC1')

    def qr_raw(self, timeout=None):
        self.last_raw = bytearray()
        self.send_raw(b'QR\r')
        return self.read_exact(QR_SIZE, timeout, what='QR reply (%d bytes)' % QR_SIZE)

    def qr(self, timeout=None):
        raw = self.qr_raw(timeout)
        check(raw[-1:] == b':', 'QR reply does not end in ":" at byte 226: last bytes %s'
              % show(raw[-8:]))
        return Record(raw[:RECORD_SIZE])

    def close(self, reset=False):
        if self.closed:
            return
        self.closed = True
        try:
            if reset:
                self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_LINGER, struct.pack('ii', 1, 0))
            self.sock.close()
        except OSError:
            pass


def parse_number(text, what='number'):
    s = text.strip()
    try:
        return float(s)
    except ValueError:
        raise CaseFailure('%s: %r is not a number' % (what, text))


def parse_numbers(text, what='numbers'):
    parts = [p for p in re.split(r'[,\s]+', text.strip()) if p]
    try:
        return [float(p) for p in parts]
    except ValueError:
        raise CaseFailure('%s: %r is not a list of numbers' % (what, text))


def match(pattern, reply, what):
    """Full match of `reply` (bytes, latin-1) against the brief's shape `pattern`."""
    s = reply.decode('latin-1') if isinstance(reply, (bytes, bytearray)) else reply
    if not re.fullmatch(pattern, s):
        raise CaseFailure('%s -> %s does not match /%s/' % (what, show(reply), pattern))
    return s


# ---------------------------------------------------------------------------------------
# UDP handle (WH, DR)
# ---------------------------------------------------------------------------------------

class Udp:
    def __init__(self, host, port):
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 1 << 21)
        self.sock.bind(('0.0.0.0' if host not in ('127.0.0.1', 'localhost') else '127.0.0.1', 0))
        self.sock.connect((host, port))

    def send(self, data):
        self.sock.send(data)

    def recv(self, timeout):
        self.sock.settimeout(timeout)
        try:
            return self.sock.recv(65536)
        except socket.timeout:
            return None
        except ConnectionRefusedError:
            raise CaseFailure('UDP: ICMP port unreachable (nothing listens on the UDP port)')

    def recv_all(self, seconds):
        """[(monotonic arrival time, datagram)] for `seconds`."""
        out = []
        end = time.monotonic() + seconds
        while True:
            remaining = end - time.monotonic()
            if remaining <= 0:
                return out
            d = self.recv(remaining)
            if d is None:
                return out
            out.append((time.monotonic(), d))

    def drain(self):
        n = 0
        self.sock.setblocking(False)
        try:
            while True:
                try:
                    self.sock.recv(65536)
                    n += 1
                except (BlockingIOError, InterruptedError):
                    return n
        finally:
            self.sock.setblocking(True)

    def wh(self, timeout=1.0):
        self.send(b'WH\r')
        d = self.recv(timeout)
        check(d is not None, 'no datagram in reply to WH over UDP within %.1f s' % timeout)
        return d

    def close(self):
        self.sock.close()


# ---------------------------------------------------------------------------------------
# The emulator process
# ---------------------------------------------------------------------------------------

class Emulator:
    LISTEN_RE = re.compile(rb'galil-emu listening on ([0-9.]+):(\d+)')

    def __init__(self, path, speed=None, fragment=False, verbose=False):
        self.args = [path, '--listen', '127.0.0.1:0']
        if speed is not None:
            self.args += ['--speed', repr(float(speed)) if speed != int(speed) else str(int(speed))]
        if fragment:
            self.args.append('--fragment-replies')
        self.verbose = verbose
        self.stderr = tempfile.TemporaryFile()
        self.stdout_lines = []
        self.proc = subprocess.Popen(self.args, stdout=subprocess.PIPE, stderr=self.stderr)
        self.host, self.port = self._wait_listening(10.0)
        threading.Thread(target=self._drain_stdout, daemon=True).start()

    def _wait_listening(self, timeout):
        fd = self.proc.stdout.fileno()
        buf = b''
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            r, _, _ = select.select([fd], [], [], max(0.0, end - time.monotonic()))
            if not r:
                break
            chunk = os.read(fd, 4096)
            if not chunk:
                try:
                    self.proc.wait(1.0)
                except subprocess.TimeoutExpired:
                    pass
                rc = self.proc.poll()
                self.stop()
                raise CaseFailure('emulator %s closed its stdout (exit %s) before printing its '
                                  'listening line; stdout %s; stderr %s'
                                  % (' '.join(self.args), rc, show(buf),
                                     show(self.stderr_tail())))
            buf += chunk
            while b'\n' in buf:
                line, buf = buf.split(b'\n', 1)
                self.stdout_lines.append(line)
                m = self.LISTEN_RE.search(line)
                if m:
                    self._rest = buf
                    return m.group(1).decode(), int(m.group(2))
        rc = self.proc.poll()
        self.stop()
        raise CaseFailure('emulator %s did not print its listening line within %.0f s '
                          '(exit %s); stdout %s; stderr %s'
                          % (' '.join(self.args), timeout, rc, show(buf),
                             show(self.stderr_tail())))

    def _drain_stdout(self):
        try:
            for line in self.proc.stdout:
                self.stdout_lines.append(line.rstrip(b'\n'))
        except (OSError, ValueError):
            pass

    def stderr_tail(self, n=800):
        try:
            self.stderr.seek(0)
            data = self.stderr.read()
            return data[-n:]
        except (OSError, ValueError):
            return b''

    def alive(self):
        return self.proc.poll() is None

    def stop(self):
        """SIGTERM; None if it ended cleanly, else why not (killed after 3 s, or a signal)."""
        if self.proc.poll() is not None:
            return None   # already gone: reported by the case driver
        self.proc.send_signal(signal.SIGTERM)
        try:
            self.proc.wait(3.0)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait(3.0)
            return 'the emulator ignored SIGTERM for 3 s (killed)'
        rc = self.proc.returncode
        if rc < 0 and rc != -signal.SIGTERM:
            return ('the emulator died of signal %d on SIGTERM; stderr %s'
                    % (-rc, show(self.stderr_tail())))
        return None


# ---------------------------------------------------------------------------------------
# Case context and registry
# ---------------------------------------------------------------------------------------

class Ctx:
    def __init__(self, host, port, udp_port, emulated, speed, verbose):
        self.host, self.port, self.udp_port = host, port, udp_port
        self.emulated = emulated
        self.speed = speed           # emulated seconds per wall second
        self.verbose = verbose
        self.notes = []
        self._open = []

    def connect(self, timeout=2.0):
        c = Galil(self.host, self.port, timeout)
        self._open.append(c)
        if not self.emulated:
            # §1.3: a controller may send a prompt on accept; drain it (case 1 checks that the
            # emulator sends nothing).
            stray = c.quiet(0.05)
            if stray:
                self.note('%s on connect, drained' % show(stray))
        return c

    def udp(self):
        u = Udp(self.host, self.udp_port)
        self._open.append(u)
        return u

    def note(self, msg):
        self.notes.append(msg)

    def log(self, msg):
        if self.verbose:
            print('    ' + msg, flush=True)

    def close_all(self):
        for s in self._open:
            try:
                s.close()
            except OSError:
                pass
        self._open = []

    def sleep_emulated(self, seconds):
        """Sleep long enough for `seconds` of emulated time at the emulator's speed."""
        time.sleep(seconds / (self.speed or 1.0))


class Case:
    def __init__(self, num, func, speed, emulator_only, fragment_subset):
        self.num, self.func, self.speed = num, func, speed
        self.emulator_only = emulator_only
        self.fragment_subset = fragment_subset
        doc = ' '.join((func.__doc__ or '').split())
        self.title = doc if len(doc) <= 100 else doc[:97] + '...'


CASES = {}


def case(num, speed=1, emulator_only=False, fragment_subset=False):
    def deco(func):
        CASES[num] = Case(num, func, speed, emulator_only, fragment_subset)
        return func
    return deco


def samples_per_ms(tm):
    return 1024.0 / tm   # TM/1024 ms per sample


# ---------------------------------------------------------------------------------------
# Helpers shared by the cases
# ---------------------------------------------------------------------------------------

INT = r'\s*-?\d+'
NUMBER = r'\s*-?\d+(?:\.\d+)?'


def four(pattern_or_values):
    if isinstance(pattern_or_values, str):
        p = pattern_or_values
        return r'\s*,\s*'.join([p] * 4)
    return r'\s*,\s*'.join(r'\s*%d(?:\.0+)?' % v for v in pattern_or_values)


def tc_code(c):
    r = c.tc1()
    s = match(r'\s*(\d+)\b[^\r\n]*\r\n:', r, 'TC1')
    return int(re.match(r'\s*(\d+)', s).group(1)), r


def set_pose(ctx, c):
    """Emulator hooks (contract): a held pose in the air, motors off, so that the sensor
    values the consistency cases compare are not all zero. Skipped on real hardware."""
    if not ctx.emulated:
        return
    c.ok('kthigh=0.3')
    c.ok('kshank=0.6')      # (a negative kshank is refused: kshank=-0.6 then khand -> ? TC 6)
    c.ok('khand=0.7')
    ctx.sleep_emulated(0.05)


def download(c, lines):
    """DL (brief §4.2, contract): 'DL' CR, the program lines each ending CR, then a line '\\'.
    ':' replies after DL and after the terminator are tolerated (0 to 3 of them, nothing
    else)."""
    c.last_raw = bytearray()
    c.send_raw(b'DL\r')
    time.sleep(0.02)
    for line in lines:
        c.send_raw(line.encode('latin-1') + b'\r')
    c.send_raw(b'\\\r')
    got = c.quiet_until_silent(0.15, 2.0)
    check(re.fullmatch(rb':{0,3}', got) is not None,
          'DL of %r answered %s (only up to three ":" are acceptable)' % (lines, show(got)))
    return got


def contour_start(c, preload, seg=b'CD 10,20,-30,40=1'):
    """SH ABCD, CM ABCD, DT -1 and `preload` segments (pipelined, each must answer ':')."""
    c.ok('SH ABCD')
    c.ok('CM ABCD')
    c.ok('DT -1')
    send_segments(c, preload, seg)


def send_segments(c, n, seg=b'CD 10,20,-30,40=1', batch=32):
    sent = 0
    while sent < n:
        k = min(batch, n - sent)
        c.last_raw = bytearray()
        c.send_raw((seg + b'\r') * k)
        units = c.read_units(k, what='%d replies to %s' % (k, show(seg)))
        bad = [u for u in units if u != b':']
        check(not bad, '%s (segment %d..%d) answered %s, expected ":" each'
              % (show(seg), sent + 1, sent + k, show(b''.join(units))))
        sent += k


def wait_record(c, pred, timeout, what):
    end = time.monotonic() + timeout
    last = None
    while time.monotonic() < end:
        last = c.qr()
        if pred(last):
            return last
        time.sleep(0.002)
    raise CaseFailure('timeout (%.1f s wall) waiting for %s; last record: cm=%s axes=%s'
                      % (timeout, what, last and last.contour_free, last and last.axes))


# ---------------------------------------------------------------------------------------
# §6 cases 1-30
# ---------------------------------------------------------------------------------------

@case(1, fragment_subset=True)
def case_01_sh(ctx):
    """`SH ABCD` -> ':' (one byte, no CR/LF, nothing after it); nothing is sent on accept
    (§1.3: "the emulator should send nothing")."""
    c = ctx.connect()
    hello = c.quiet(0.05)
    check(not hello, 'bytes sent on accept, before any command: %s' % show(hello))
    c.expect('SH ABCD', b':')
    extra = c.quiet(0.05)
    check(not extra, 'bytes after the ":" of SH ABCD: %s' % show(extra))


@case(2, fragment_subset=True)
def case_02_lowercase(ctx):
    """`bg` -> '?' (one byte); `TC1` -> /\\s*1\\s+Unrecognized command\\r\\n:/."""
    c = ctx.connect()
    c.expect('bg', b'?')
    extra = c.quiet(0.05)
    check(not extra, 'bytes after the "?" of bg: %s' % show(extra))
    match(r'\s*1\s+Unrecognized command\r\n:', c.tc1(), 'TC1 after bg')


@case(3, fragment_subset=True)
def case_03_tc_clears(ctx):
    """After case 2 (bg, TC1), a second `TC1` -> /\\s*0\\b.*\\r\\n:/ (the latch was cleared)."""
    c = ctx.connect()
    c.expect('bg', b'?')
    match(r'\s*1\s+Unrecognized command\r\n:', c.tc1(), 'first TC1 after bg')
    match(r'\s*0\b[^\r\n]*\r\n:', c.tc1(), 'second TC1')


@case(4, fragment_subset=True)
def case_04_two_subcommands(ctx):
    """`SHA;SHB` -> '::' exactly (one terminator per sub-command)."""
    c = ctx.connect()
    c.expect('SHA;SHB', b'::')
    extra = c.quiet(0.05)
    check(not extra, 'bytes after "::": %s' % show(extra))


@case(5, fragment_subset=True)
def case_05_tp(ctx):
    """`TPA` -> one integer CR LF ':'; `TP` -> four comma-separated integers CR LF ':'."""
    c = ctx.connect()
    match(INT + r'\r\n:', c.command('TPA'), 'TPA')
    match(four(INT) + r'\r\n:', c.command('TP'), 'TP')


@case(6, fragment_subset=True)
def case_06_kp(ctx):
    """`KP 12,14,16,20` -> ':'; `KP ?,?,?,?` -> 12, 14, 16, 20 (decimals/spaces allowed)."""
    c = ctx.connect()
    c.expect('KP 12,14,16,20', b':')
    match(four([12, 14, 16, 20]) + r'\r\n:', c.command('KP ?,?,?,?'), 'KP ?,?,?,?')


@case(7)
def case_07_kp_positional(ctx):
    """`KP ,,8` -> ':' and only axis C changes: `KP ?,?,?,?` -> 12, 14, 8, 20."""
    c = ctx.connect()
    c.expect('KP 12,14,16,20', b':')
    c.expect('KP ,,8', b':')
    match(four([12, 14, 8, 20]) + r'\r\n:', c.command('KP ?,?,?,?'), 'KP ?,?,?,? after KP ,,8')


@case(8)
def case_08_out_of_range(ctx):
    """`KP 2000` -> '?'; `TC1` -> code 6 "Number out of range" (text matched case-insensitively)."""
    c = ctx.connect()
    c.expect('KP 2000', b'?')
    match(r'\s*6\s+(?i:number out of range)\s*\r\n:', c.tc1(), 'TC1 after KP 2000')


@case(9, fragment_subset=True)
def case_09_identity(ctx):
    """^R^V (0x12 0x16 CR) -> /DMC4040 Rev [0-9.]+[a-z]*\\r\\n:/, character 5 (0-based) = '4'."""
    c = ctx.connect()
    c.last_raw = bytearray()
    c.send_raw(b'\x12\x16\r')
    r = b''.join(c.read_units(1, what='reply to ^R^V'))
    match(r'DMC4040 Rev [0-9.]+[a-z]*\r\n:', r, '^R^V')
    check(r[5:6] == b'4', '^R^V: character 5 (0-based) of %s is not "4"' % show(r))


@case(10, fragment_subset=True)
def case_10_qz(ctx):
    """`QZ` -> 4, 52, 26, 36 CR LF ':' (exactly three commas)."""
    c = ctx.connect()
    r = c.command('QZ')
    match(r'\s*4\s*,\s*52\s*,\s*26\s*,\s*36\r\n:', r, 'QZ')
    check(r.count(b',') == 3, 'QZ: %s has not exactly three commas' % show(r))


@case(11)
def case_11_wh(ctx):
    """`WH` over TCP -> /IH[A-H]\\r\\n:/; the same bytes as a UDP datagram from a new peer ->
    one datagram IH<x> CR LF ':' with a letter other than the TCP handle's."""
    c = ctx.connect()
    r = c.command('WH')
    match(r'IH[A-H]\r\n:', r, 'WH over TCP')
    u = ctx.udp()
    d = u.wh()
    match(r'IH[A-H]\r\n:', d, 'WH over UDP (the datagram)')
    check(d[2] != r[2], 'UDP handle %s is the TCP handle %s' % (show(d), show(r)))
    more = u.recv(0.1)
    check(more is None, 'a second datagram after the UDP WH reply: %s' % show(more))
    ctx.log('TCP %s, UDP %s' % (show(r), show(d)))


@case(12, fragment_subset=True)
def case_12_qr(ctx):
    """`QR` -> exactly 227 bytes: 0x87 0x0F 0xE2 0x00 header, byte 226 ':', nothing after."""
    c = ctx.connect()
    raw = c.qr_raw()
    check(len(raw) == QR_SIZE, 'QR: %d bytes' % len(raw))
    check(raw[0:4] == b'\x87\x0f\xe2\x00', 'QR header %s, expected 87 0f e2 00'
          % hexdump(raw, 0, 4))
    check(raw[226:227] == b':', 'QR byte 226 is %s, expected ":"' % show(raw[226:227]))
    extra = c.quiet(0.05)
    check(not extra, 'bytes after the 227-byte QR reply: %s' % show(extra))
    match(r'IH[A-H]\r\n:', c.command('WH'), 'WH after QR (framing still in step)')
    ctx.log('QR sample %d' % Record(raw[:226]).sample)


@case(13)
def case_13_motor_off_bit(ctx):
    """After `MO` each axis status (bytes 82, 118, 154, 190) has bit 0 set (and MG _MOx = 1);
    after `SH` bit 0 is clear in all four."""
    c = ctx.connect()
    c.expect('MO', b':')
    rec = c.qr()
    for i, a in enumerate(rec.axes):
        check(rec.raw[82 + 36 * i] & 1, 'after MO axis %s status byte %d = 0x%02x, bit 0 clear'
              % (AXES[i], 82 + 36 * i, rec.raw[82 + 36 * i]))
        check(c.mg('_MO' + AXES[i]) == 1, 'after MO, MG _MO%s is not 1' % AXES[i])
    c.expect('SH', b':')
    rec = c.qr()
    for i, a in enumerate(rec.axes):
        check(not rec.raw[82 + 36 * i] & 1, 'after SH axis %s status byte %d = 0x%02x, bit 0 set'
              % (AXES[i], 82 + 36 * i, rec.raw[82 + 36 * i]))


@case(14, fragment_subset=True)
def case_14_dp(ctx):
    """With motors off, `DP 1000,-2000,0,0` -> ':'; record motor position A (offset 90) = 1000,
    B (126) = -2000 (and, emulator assumption, the references too); `TPA` -> 1000."""
    c = ctx.connect()
    c.expect('MO', b':')
    c.expect('DP 1000,-2000,0,0', b':')
    rec = c.qr()
    pa, = struct.unpack_from('<l', rec.raw, 90)
    pb, = struct.unpack_from('<l', rec.raw, 126)
    check(pa == 1000 and pb == -2000, 'after DP: record offsets 90/126 = %d/%d (bytes %s / %s), '
          'expected 1000/-2000' % (pa, pb, hexdump(rec.raw, 90, 94), hexdump(rec.raw, 126, 130)))
    if ctx.emulated:
        check(rec.axes[0].ref == 1000 and rec.axes[1].ref == -2000,
              'after DP: reference A/B = %d/%d, expected 1000/-2000 (brief: DP sets both)'
              % (rec.axes[0].ref, rec.axes[1].ref))
    match(r'\s*1000\r\n:', c.command('TPA'), 'TPA after DP')


def bracket(value, a, b, tol):
    lo, hi = min(a, b) - tol, max(a, b) + tol
    return lo <= value <= hi


@case(15)
def case_15_aux(ctx):
    """Consistency (the plant owns the sensors): record offset 98 (aux A) equals the `TDA` reply
    and offsets 98/134/170/206 the four `TD` values. The value is read between two QRs and must
    equal one within the range they span (the held robot is still). The emulator is first put
    in a held pose (kthigh/kshank/khand) so the encoders are not all at zero."""
    c = ctx.connect()
    set_pose(ctx, c)
    r1 = c.qr()
    tda = c.command('TDA')
    td = c.command('TD')
    r2 = c.qr()
    s = match(INT + r'\r\n:', tda, 'TDA')
    v = int(s[:-3])
    a1, = struct.unpack_from('<l', r1.raw, 98)
    a2, = struct.unpack_from('<l', r2.raw, 98)
    check(bracket(v, a1, a2, 0), 'TDA -> %s but record offset 98 = %d / %d (before/after)'
          % (show(tda), a1, a2))
    s = match(four(INT) + r'\r\n:', td, 'TD')
    vals = parse_numbers(s[:-3], 'TD')
    for i in range(4):
        check(bracket(vals[i], r1.axes[i].aux, r2.axes[i].aux, 0),
              'TD -> %s: axis %s %d, record aux (offset %d) %d / %d'
              % (show(td), AXES[i], vals[i], 98 + 36 * i, r1.axes[i].aux, r2.axes[i].aux))
    ctx.log('aux %s' % [a.aux for a in r2.axes])


@case(16)
def case_16_analog(ctx):
    """Consistency: `MG @AN[n]` -> / ?-?d+.dddd\\r\\n:/ (VF 10.4) equals the analog field of
    axis block n (offset 110 for n=1) / 3276.8 within 1 LSB of the record (1/3276.8 V) plus
    the 4-decimal rounding, n = 1..4, bracketed by a QR before and after."""
    c = ctx.connect()
    set_pose(ctx, c)
    r1 = c.qr()
    replies = [c.command('MG @AN[%d]' % n) for n in range(1, 5)]
    r2 = c.qr()
    tol = 1 / 3276.8 + 0.00005
    for n, r in enumerate(replies, 1):
        s = match(r'\s*-?\d+\.\d{4}\r\n:', r, 'MG @AN[%d]' % n)
        v = float(s[:-3])
        raw1, = struct.unpack_from('<h', r1.raw, 110 + 36 * (n - 1))
        raw2, = struct.unpack_from('<h', r2.raw, 110 + 36 * (n - 1))
        check(bracket(v, raw1 / 3276.8, raw2 / 3276.8, tol),
              'MG @AN[%d] -> %s but record offset %d = %d / %d (%.4f / %.4f V)'
              % (n, show(r), 110 + 36 * (n - 1), raw1, raw2, raw1 / 3276.8, raw2 / 3276.8))
    ctx.log('analog %s' % [a.analog for a in r2.axes])


@case(17)
def case_17_inputs(ctx):
    """Consistency: `MG @IN[n]` -> 0 or 1 (optionally with decimals) CR LF ':' and equals bit
    n-1 of record byte 6 (for n=2: bit 1), n = 1..8, bracketed by a QR before and after."""
    c = ctx.connect()
    set_pose(ctx, c)
    r1 = c.qr()
    replies = [c.command('MG @IN[%d]' % n) for n in range(1, 9)]
    r2 = c.qr()
    for n, r in enumerate(replies, 1):
        s = match(r'\s*[01](?:\.0+)?\r\n:', r, 'MG @IN[%d]' % n)
        v = int(float(s[:-3]))
        check(v in (r1.input_bit(n), r2.input_bit(n)),
              'MG @IN[%d] -> %s but record byte 6 = 0x%02x / 0x%02x (bit %d)'
              % (n, show(r), r1.raw[6], r2.raw[6], n - 1))
    ctx.log('inputs byte 6 = 0x%02x' % r2.raw[6])


def check_datagram(d, what):
    check(len(d) == RECORD_SIZE, '%s: %d bytes, expected %d: %s' % (what, len(d), RECORD_SIZE,
                                                                   show(d[:16])))
    check(d[0:4] == b'\x87\x0f\xe2\x00', '%s: header %s, expected 87 0f e2 00'
          % (what, hexdump(d, 0, 4)))
    return Record(d)


def udp_handle(ctx):
    u = ctx.udp()
    d = u.wh()
    s = match(r'IH([A-H])\r\n:', d, 'WH over UDP')
    return u, ord(s[2]) - ord('A')


@case(18, speed=2)
def case_18_dr(ctx):
    """`DR 2,<udp handle>` -> ':'; the UDP peer then receives datagrams of exactly 226 bytes (no
    ':'), header 87 0F E2 00, sample numbers advancing by exactly 2 per datagram, at one per
    2 samples of emulated time: 512 * speed datagrams per wall second within 5 % (measured
    over 0.5 s; the emulator runs at --speed 2 here so the speed scaling is exercised); then
    the same for `DR 4,<h>` (steps of 4, 256 * speed per second) over 0.3 s."""
    c = ctx.connect()
    u, h = udp_handle(ctx)
    c.expect('DR 2,%d' % h, b':')
    got = u.recv_all(0.6)
    c.expect('DR 0', b':')
    check(len(got) >= 10, 'only %d datagrams in 0.6 s after DR 2,%d' % (len(got), h))
    got = got[1:]   # the first may have queued behind the reply
    recs = [check_datagram(d, 'datagram %d' % i) for i, (_, d) in enumerate(got)]
    steps = [sample_diff(a.sample, b.sample) for a, b in zip(recs, recs[1:])]
    bad = [(i, s) for i, s in enumerate(steps) if s != 2]
    check(not bad, 'sample number steps other than 2: %s (first samples %s)'
          % (bad[:10], [r.sample for r in recs[:12]]))
    dt = got[-1][0] - got[0][0]
    rate = (len(got) - 1) / dt
    expect = 1024.0 / 2 * ctx.speed
    check(abs(rate / expect - 1) <= 0.05, '%.1f datagrams per wall second, expected %.1f '
          '(speed %g, TM 1000) within 5 %%' % (rate, expect, ctx.speed))
    ctx.log('%d datagrams, %.1f/s (expected %.1f)' % (len(got), rate, expect))
    # n other than 2: DR 4 -> steps of 4, half the rate.
    u.drain()
    c.expect('DR 4,%d' % h, b':')
    got = u.recv_all(0.3)
    c.expect('DR 0', b':')
    check(len(got) >= 10, 'only %d datagrams in 0.3 s after DR 4,%d' % (len(got), h))
    recs = [check_datagram(d, 'DR 4 datagram %d' % i) for i, (_, d) in enumerate(got[1:])]
    steps = [sample_diff(a.sample, b.sample) for a, b in zip(recs, recs[1:])]
    bad = [(i, s) for i, s in enumerate(steps) if s != 4]
    check(not bad, 'DR 4: sample number steps other than 4: %s' % bad[:10])
    rate = (len(recs) - 1) / (got[-1][0] - got[1][0])
    expect = 1024.0 / 4 * ctx.speed
    check(abs(rate / expect - 1) <= 0.05, 'DR 4: %.1f datagrams per wall second, expected %.1f '
          'within 5 %%' % (rate, expect))


@case(19, speed=1)
def case_19_dr_stop(ctx):
    """`DR 0` -> ':' and datagrams stop: after the ':' no datagram carries a sample number later
    than that of a QR read right after it (datagrams already in flight are allowed), and none
    arrives at all from 50 ms after the ':' on (watched for 0.3 s)."""
    c = ctx.connect()
    u, h = udp_handle(ctx)
    c.expect('DR 2,%d' % h, b':')
    first = u.recv_all(0.1)
    check(len(first) >= 5, 'only %d datagrams in 100 ms after DR 2,%d' % (len(first), h))
    u.drain()
    c.expect('DR 0', b':')
    t_colon = time.monotonic()
    q = c.qr().sample
    after = u.recv_all(0.35)
    newer = [Record(d).sample for _, d in after
             if len(d) == RECORD_SIZE and sample_diff(q, Record(d).sample) > 0]
    check(not newer, 'datagrams newer than the QR after DR 0 (sample %d): %s' % (q, newer))
    late = [(round(t - t_colon, 3), Record(d).sample if len(d) == RECORD_SIZE else show(d))
            for t, d in after if t - t_colon > 0.05]
    check(not late, 'datagrams later than 50 ms after DR 0\'s ":": %s' % late)
    ctx.log('%d datagram(s) in flight after the ":"' % len(after))


@case(20, speed=1)
def case_20_time_base(ctx):
    """`TM ?` -> 1000 (optionally with decimals) CR LF ':'; at TM 1000 and --speed 1 the record
    sample number (and TIME) advance by 1024 per second: measured over 2 s of wall time with
    the midpoints of QR round trips, within +-1 % (1000/s, the 1 ms misreading, is 2.3 % off)."""
    c = ctx.connect()
    match(r'\s*1000(?:\.0+)?\r\n:', c.command('TM ?'), 'TM ?')

    def stamp():
        t0 = time.monotonic()
        rec = c.qr()
        t1 = time.monotonic()
        tm0 = time.monotonic()
        tv = c.mg('TIME')
        tm1 = time.monotonic()
        return (t0 + t1) / 2, rec.sample, (tm0 + tm1) / 2, tv

    a = stamp()
    time.sleep(2.0)
    b = stamp()
    rate = sample_diff(a[1], b[1]) / (b[0] - a[0])
    if b[0] - a[0] > 60:
        raise CaseFailure('measurement took too long')
    rate_time = (b[3] - a[3]) / (b[2] - a[2])
    ctx.log('sample rate %.1f/s, TIME rate %.1f/s' % (rate, rate_time))
    check(abs(rate / 1024 - 1) <= 0.01, 'record sample number advanced %.1f per wall second at '
          'speed 1, expected 1024 within 1 %% (samples %d -> %d in %.3f s)'
          % (rate, a[1], b[1], b[0] - a[0]))
    check(abs(rate_time / 1024 - 1) <= 0.01, 'TIME advanced %.1f per wall second, expected 1024 '
          'within 1 %% (%g -> %g)' % (rate_time, a[3], b[3]))


@case(21, fragment_subset=True)
def case_21_cm(ctx):
    """`CM ABCD` -> ':' (after SH ABCD); `MG _CM` -> 511 (optionally .0000) CR LF ':';
    record bytes 60-61 = FF 01."""
    c = ctx.connect()
    c.expect('SH ABCD', b':')
    c.expect('CM ABCD', b':')
    match(r'\s*511(?:\.0+)?\r\n:', c.command('MG _CM'), 'MG _CM')
    rec = c.qr()
    check(rec.raw[60:62] == b'\xff\x01', 'record bytes 60-61 = %s, expected ff 01'
          % hexdump(rec.raw, 60, 62))


def check_interpolated(rec, r0, unit=(5, 10, -15, 20)):
    """Reference deltas at any sample of CD 10,20,-30,40=1 segments: k * (5, 10, -15, 20)."""
    d = [a - b for a, b in zip(rec.refs(), r0)]
    k = d[0] // unit[0] if unit[0] else 0
    return d == [k * x for x in unit], d


@case(22, fragment_subset=True)
def case_22_dt_pause(ctx):
    """`DT -1` -> ':'; five `CD 10,20,-30,40=1` -> five ':'; `_CM` = 506; references unchanged
    while paused (and motor positions within 5 counts) over >= 50 samples. `DT 1` -> ':';
    once drained (not before 10 samples after the last paused record) the references have
    advanced by exactly 50, 100, -150, 200 and `_CM` = 511; every record caught mid-way has
    the four axes in step (reference deltas k*(5, 10, -15, 20), as linear interpolation of
    10, 20, -30, 40 over 2 samples gives)."""
    c = ctx.connect()
    c.expect('SH ABCD', b':')
    c.expect('CM ABCD', b':')
    r0 = c.qr()
    c.expect('DT -1', b':')
    for i in range(5):
        c.expect('CD 10,20,-30,40=1', b':')
    match(r'\s*506(?:\.0+)?\r\n:', c.command('MG _CM'), 'MG _CM after five paused CD')
    r1 = c.qr()
    ctx.sleep_emulated(0.05)
    r2 = c.qr()
    check(sample_diff(r1.sample, r2.sample) >= 40, 'emulated time did not pass: samples %d -> %d'
          % (r1.sample, r2.sample))
    for r in (r1, r2):
        check(r.refs() == r0.refs(), 'references moved while paused (DT -1): %s -> %s'
              % (r0.refs(), r.refs()))
        moved = [abs(a - b) for a, b in zip(r.positions(), r0.positions())]
        check(max(moved) <= 5, 'motor positions moved while paused: %s -> %s'
              % (r0.positions(), r.positions()))
        check(r.contour_free == 506, 'record _CM %d while paused, expected 506' % r.contour_free)
    c.expect('DT 1', b':')
    mid = []
    end = time.monotonic() + 2.0
    while True:
        r = c.qr()
        if r.contour_free == CM_EMPTY and r.refs() == [a + d for a, d in
                                                        zip(r0.refs(), (50, 100, -150, 200))]:
            break
        mid.append(r)
        check(time.monotonic() < end, 'contour did not complete within 2 s: last record cm=%d '
              'refs %s (start %s)' % (r.contour_free, r.refs(), r0.refs()))
    check(sample_diff(r2.sample, r.sample) >= 10, 'five 2-sample segments completed in %d '
          'samples (records %d -> %d)' % (sample_diff(r2.sample, r.sample), r2.sample, r.sample))
    for m in mid:
        ok, d = check_interpolated(m, r0.refs())
        check(ok, 'mid-contour record (sample %d) reference deltas %s are not k*(5,10,-15,20)'
              % (m.sample, d))
    match(r'\s*511(?:\.0+)?\r\n:', c.command('MG _CM'), 'MG _CM after the contour ran')
    ctx.log('%d records caught mid-contour; done at sample %d (+%d)'
            % (len(mid), r.sample, sample_diff(r2.sample, r.sample)))


@case(23)
def case_23_contour_status(ctx):
    """While segments execute each axis status has bit 6 (contour) set and stop code 50 (60
    pre-loaded segments, so that records are caught mid-way); once the buffer is empty but
    before the terminator the references stay constant (over >= 50 samples), the record error
    byte is 0 and TC1 reads 0 (no error on plain starvation), and bit 6 is still set
    (interpretation: contour mode lasts until the terminator, case 24)."""
    c = ctx.connect()
    contour_start(c, 60)
    r0 = c.qr()
    c.expect('DT 1', b':')
    caught = 0
    end = time.monotonic() + 2.0
    while True:
        r = c.qr()
        if r.contour_free == CM_EMPTY:
            break
        caught += 1
        for i, a in enumerate(r.axes):
            check(a.contour and a.stop_code == 50,
                  'mid-contour (cm=%d) axis %s status 0x%04x (bit 6 %s), stop code %d; expected '
                  'bit 6 set and stop code 50' % (r.contour_free, AXES[i], a.status,
                                                  'set' if a.contour else 'clear', a.stop_code))
        check(time.monotonic() < end, 'buffer not empty after 2 s (cm=%d)' % r.contour_free)
    check(caught > 0, 'no record caught while the 60 segments executed')
    ctx.sleep_emulated(0.005)
    ra = c.qr()
    ctx.sleep_emulated(0.05)
    rb = c.qr()
    want = [a + 60 * d for a, d in zip(r0.refs(), (10, 20, -30, 40))]
    check(ra.refs() == want, 'after 60 segments references %s, expected %s' % (ra.refs(), want))
    check(rb.refs() == ra.refs(), 'references moved while starved: %s -> %s (samples %d -> %d)'
          % (ra.refs(), rb.refs(), ra.sample, rb.sample))
    check(rb.error_code == 0, 'record error byte 50 = %d while starved' % rb.error_code)
    code, raw = tc_code(c)
    check(code == 0, 'TC1 while starved -> %s, expected code 0' % show(raw))
    for i, a in enumerate(rb.axes):
        check(a.contour, 'starved, before the terminator: axis %s status 0x%04x has bit 6 clear '
              '(contour mode should last until CD 0,0,0,0=0)' % (AXES[i], a.status))
    ctx.log('%d records mid-contour; starved stop codes %s'
            % (caught, [a.stop_code for a in rb.axes]))


@case(24)
def case_24_terminator(ctx):
    """`CD 0,0,0,0=0` -> ':'; once drained contour mode ends (status bit 6 clear, stop code 51
    on every axis), and `CD 1,1,1,1` without a new `CM` -> '?' (its TC code is reported)."""
    c = ctx.connect()
    contour_start(c, 3)
    c.expect('DT 1', b':')
    c.expect('CD 0,0,0,0=0', b':')
    r = wait_record(c, lambda r: r.contour_free == CM_EMPTY and not any(a.contour for a in r.axes),
                    2.0, 'the buffer to drain and status bit 6 to clear after CD 0,0,0,0=0')
    for i, a in enumerate(r.axes):
        check(a.stop_code == 51, 'after the terminator axis %s stop code %d, expected 51'
              % (AXES[i], a.stop_code))
    c.expect('CD 1,1,1,1', b'?')
    code, raw = tc_code(c)
    check(code != 0, 'TC1 after the rejected CD -> %s (code 0)' % show(raw))
    ctx.note('rejected CD: TC1 %s' % show(raw))


@case(25)
def case_25_cd0_variable(ctx):
    """`CD0=0` (no space) -> ':' and is a variable assignment (`MG CD0` -> 0): contour mode
    continues (bit 6 still set on every axis) and a following `CD 1,1,1,1` -> ':'."""
    c = ctx.connect()
    contour_start(c, 2)
    c.expect('DT 1', b':')
    c.expect('CD0=0', b':')
    match(r'\s*0(?:\.0+)?\r\n:', c.command('MG CD0'), 'MG CD0')
    ctx.sleep_emulated(0.02)
    r = c.qr()
    for i, a in enumerate(r.axes):
        check(a.contour, 'after CD0=0 axis %s status 0x%04x: bit 6 clear (contour ended)'
              % (AXES[i], a.status))
    c.expect('CD 1,1,1,1', b':')
    c.expect('CD 0,0,0,0=0', b':')


@case(26, emulator_only=True)
def case_26_full_buffer(ctx):
    """Emulator policy: with the buffer full (`DT -1`, 511 segments, `MG _CM` -> 0),
    `CD 1,1,1,1` -> '?' (its TC code is reported)."""
    c = ctx.connect()
    contour_start(c, 511, b'CD 0,0,0,0')
    match(r'\s*0(?:\.0+)?\r\n:', c.command('MG _CM'), 'MG _CM with 511 segments buffered')
    c.expect('CD 1,1,1,1', b'?')
    code, raw = tc_code(c)
    ctx.note('CD into a full buffer: TC1 %s' % show(raw))


@case(27)
def case_27_error_byte(ctx):
    """Record byte 50 = 0 at first, 1 after `bg` -> '?', and 0 again after `TC1` was read."""
    c = ctx.connect()
    r = c.qr()
    check(r.error_code == 0, 'record byte 50 = %d before any error' % r.error_code)
    c.expect('bg', b'?')
    r = c.qr()
    check(r.error_code == 1, 'record byte 50 = %d after bg -> ?, expected 1' % r.error_code)
    match(r'\s*1\s+Unrecognized command\r\n:', c.tc1(), 'TC1')
    r = c.qr()
    check(r.error_code == 0, 'record byte 50 = %d after TC1, expected 0' % r.error_code)


@case(28)
def case_28_cw(ctx):
    """`CW 1` -> ':'. A second handle takes unsolicited output (`CF I`); on the emulator a
    program `MG "KURMET"` is downloaded and run (`XQ #KMSG,2`): any unsolicited bytes must all
    have bit 7 set and read KURMET once masked. If the emulator emits no unsolicited text, the
    case says so and checks only that solicited replies on both handles stay 7-bit."""
    c = ctx.connect()
    k = ctx.connect()
    c.expect('CW 1', b':')
    k.expect('CF I', b':')
    unsolicited = b''
    if ctx.emulated:
        download(c, ['#KMSG', 'MG "KURMET"', 'EN'])
        r = c.command('XQ #KMSG,2')
        if r != b':':
            ctx.note('XQ #KMSG,2 -> %s' % show(r))
            if r == b'?':
                ctx.note('TC1 %s' % show(c.tc1()))
        unsolicited = bytes(k.unsolicited) + k.quiet(0.3)
        stray = bytes(c.unsolicited) + c.quiet(0.05)
        check(not stray, 'bytes on the command handle (not the CF handle) after XQ: %s'
              % show(stray))
    if unsolicited:
        low = [b for b in unsolicited if not b & 0x80]
        check(not low, 'unsolicited bytes without bit 7 after CW 1: %s' % show(unsolicited))
        text = bytes(b & 0x7F for b in unsolicited)
        check(b'KURMET' in text, 'unsolicited text (masked) %s does not contain KURMET'
              % show(text))
        ctx.note('unsolicited text %s arrived with bit 7 set' % show(text))
    else:
        ctx.note('no unsolicited text emitted; checked only that solicited replies stay 7-bit')
    for h in (c, k):
        for line, pattern in (('MG "hello"', r'\s*hello\r\n:'), ('TPA', INT + r'\r\n:'),
                              ('QZ', r'\s*4\s*,\s*52\s*,\s*26\s*,\s*36\r\n:')):
            r = h.command(line)
            high = [x for x in h.last_raw if x & 0x80]
            check(not high, 'solicited reply to %s carries high-bit bytes: %s'
                  % (line, show(bytes(h.last_raw))))
            match(pattern, r, line + ' after CW 1')


def refused(ctx, timeout=1.0):
    """True if a new TCP connection is refused, reset or closed without answering WH."""
    try:
        s = socket.create_connection((ctx.host, ctx.port), timeout=timeout)
    except (ConnectionRefusedError, ConnectionResetError):
        return True, 'connect refused'
    except socket.timeout:
        return False, 'connect timed out'
    try:
        s.settimeout(timeout)
        try:
            s.sendall(b'WH\r')
        except (BrokenPipeError, ConnectionResetError):
            return True, 'reset on send'
        try:
            d = s.recv(100)
        except ConnectionResetError:
            return True, 'reset'
        except socket.timeout:
            return False, 'accepted, and silent for %.1f s after WH' % timeout
        if not d:
            return True, 'closed (EOF)'
        return False, 'accepted and answered WH with %s' % show(d)
    finally:
        s.close()


def closed_by_peer(g, timeout=1.0):
    try:
        d = g.quiet(timeout)
    except OSError:
        return True
    if d:
        return False
    # quiet() returns b'' both on silence and on EOF/reset: probe once more.
    g.sock.settimeout(0.05)
    try:
        return g.sock.recv(1) == b''
    except socket.timeout:
        return False
    except ConnectionResetError:
        return True


@case(29)
def case_29_handles(ctx):
    """After a first connection cleared stale handles (`IHT=>-3` -> ':'), eight TCP
    connections each get a distinct handle A-H (`WH`); a ninth is refused (reset,
    or closed without a reply) within 1 s; `TH` lists eight busy handles (IHx lines without
    AVAILABLE); `IHT=>-3` from one of them -> ':' and the other seven are closed by the
    server within 1 s, while the sender keeps working and a new connection is accepted."""
    conns, letters = [], []
    # Earlier sessions' handles (UDP handles are never closed by the peer going away) are
    # cleared first, as EPICS does on connect (§4.1): needed with --connect.
    first = ctx.connect()
    first.expect('IHT=>-3', b':')
    first.close()
    for i in range(8):
        # A handle closed just before (the previous case) may take a moment to be freed.
        end = time.monotonic() + 2.0
        while True:
            try:
                g = ctx.connect()
                letters.append(match(r'IH([A-H])\r\n:', g.command('WH'), 'WH')[2])
                conns.append(g)
                break
            except (OSError, ConnectionClosedError) as e:
                if time.monotonic() > end:
                    raise CaseFailure('connection %d of 8 not usable within 2 s: %s' % (i + 1, e))
                time.sleep(0.05)
    check(len(set(letters)) == 8, 'handles of eight connections: %s' % letters)
    ok, how = refused(ctx)
    check(ok, 'ninth connection not refused: %s' % how)
    ctx.log('ninth connection: %s' % how)
    th = conns[0].command('TH')
    check(th.endswith(b'\r\n:'), 'TH reply %s' % show(th))
    lines = th[:-3].decode('latin-1').split('\r\n')
    busy = [ln for ln in lines if re.match(r'\s*IH[A-H]\b', ln) and 'AVAILABLE' not in ln]
    check(len(busy) == 8, 'TH lists %d busy handles, expected 8: %s' % (len(busy), show(th)))
    conns[0].expect('IHT=>-3', b':')
    still = [letters[i] for i, g in enumerate(conns[1:], 1) if not closed_by_peer(g)]
    check(not still, 'after IHT=>-3 handles %s are still open' % still)
    check(match(r'IH([A-H])\r\n:', conns[0].command('WH'), 'WH')[2] == letters[0],
          'the sender of IHT=>-3 changed handle')
    g = ctx.connect()
    match(r'IH[A-H]\r\n:', g.command('WH'), 'WH on a new connection after IHT=>-3')


# Case 30: client self-test over a socket pair, then the fragment subset against an emulator
# started with --fragment-replies (run by the driver, see run_case()).

def selftest_framing():
    """The client's own framing against replies split at every boundary the brief names."""
    problems = []
    rec = bytearray(RECORD_SIZE)
    rec[0:4] = b'\x87\x0f\xe2\x00'
    for i in range(4, RECORD_SIZE):
        rec[i] = 0x3A if i % 3 else 0x0D       # colons and CRs inside the binary
    scenarios = [
        ('MG _CM', [b' 511.0000', b'\r', b'\n', b':'], b' 511.0000\r\n:', 'text'),
        ('SHA;SHB', [b':', b':'], b'::', 'text'),
        ('bg', [b'?'], b'?', 'text'),
        ('TP', [b' 1', b', -2, 3', b', 4\r\n', b':'], b' 1, -2, 3, 4\r\n:', 'text'),
        ('TH', [b'IHA TCP PORT 23\r', b'\nIHB AVAILABLE\r\n:'],
         b'IHA TCP PORT 23\r\nIHB AVAILABLE\r\n:', 'text'),
        ('QR', [bytes(rec[:100]), bytes(rec[100:]) + b':'], bytes(rec) + b':', 'qr'),
        ('QR', [bytes([b]) for b in bytes(rec) + b':'], bytes(rec) + b':', 'qr'),
        ('WH', [b'\xc8\xc9', b'IHA\r\n', b'\xa1', b':'], b'IHA\r\n:', 'text'),  # unsolicited
    ]
    for cmd, pieces, want, kind in scenarios:
        a, b = socket.socketpair()
        try:
            def serve():
                a.recv(100)
                for p in pieces:
                    a.sendall(p)
                    time.sleep(0.002)
            t = threading.Thread(target=serve, daemon=True)
            t.start()
            g = Galil(sock=b, timeout=2.0)
            if kind == 'qr':
                got = g.qr_raw()
            else:
                got = g.command(cmd)
            t.join()
            if got != want:
                problems.append('%s: parsed %s from %s' % (cmd, show(got), pieces[:4]))
        finally:
            a.close()
            b.close()
    return problems


@case(30, emulator_only=True)
def case_30_fragments(ctx):
    """Replies split at arbitrary byte boundaries parse identically: (a) the client's framing
    self-test over a socket pair (CR, LF, ':' in separate segments; a QR of colons and CRs in
    two segments and byte by byte; unsolicited high-bit bytes interleaved); (b) cases 1-6, 9,
    10, 12, 14, 21, 22 again against an emulator started with --fragment-replies."""
    problems = selftest_framing()
    check(not problems, 'client self-test: %s' % '; '.join(problems))
    # (b) needs emulators started with --fragment-replies: run_case() does it.


# ---------------------------------------------------------------------------------------
# Safety cases beyond §6: the #KWATCH watchdog (emulator contract)
# ---------------------------------------------------------------------------------------

def arm_watchdog(ctx, c, kwdog=None):
    """kwdtrip=0, optionally kwdog=N, DL of #KWATCH, XQ #KWATCH,1; returns (kwdog, TM).
    An unassigned kwdog may read as '?' (an undefined variable): then the contract's default
    4 is assumed and a note says so."""
    c.ok('kwdtrip=0')
    if kwdog is not None:
        c.ok('kwdog=%d' % kwdog)
    unit = c.transact('MG kwdog')[0]
    if unit == b'?':
        code = c.tc1()
        if kwdog is not None:
            raise CaseFailure('MG kwdog -> ? after kwdog=%d (TC1 %s)' % (kwdog, show(code)))
        ctx.note('MG kwdog -> ? (TC1 %s) before any assignment: contract default 4 assumed'
                 % show(code))
        dog = 4
    else:
        dog = parse_number(unit[:-3].decode('latin-1'), 'MG kwdog')
    download(c, ['#KWATCH', 'EN'])
    c.expect('XQ #KWATCH,1', b':')
    tm = parse_number(c.ask('TM ?'), 'TM ?')
    return int(dog), tm


def stream_zero_segments(c, seconds, target):
    """Keep `target` zero segments in the buffer (paced on _CM, not on wall time)."""
    sent = 0
    lowest = CM_EMPTY
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        free = int(c.mg('_CM'))
        used = CM_EMPTY - free
        lowest = min(lowest, used)
        n = target - used
        if n > 0:
            send_segments(c, n, b'CD 0,0,0,0', batch=n)
            sent += n
    return sent, lowest


def motors_off(ctx, g):
    vals = [g.mg('_MO' + ax) for ax in AXES]
    rec = g.qr()
    bits = [a.motor_off for a in rec.axes]
    return vals, bits


@case(31, emulator_only=True)
def case_31_cut_socket(ctx):
    """Watchdog, link cut: SH ABCD, CM ABCD, DT -1, 4 zero segments, DT 1, zero segments
    streamed for 0.5 s keeping ~20 in the buffer (paced on _CM), TIME read after the last one,
    then the streaming socket is closed with a TCP reset (SO_LINGER 0). From a second
    connection: kwdtrip = 1 within 1 s, MG _MOA.._MOD = 1 and status bit 0 set on all axes,
    and TIME of last segment <= kwdtime <= that + 10 ms of emulated time (10*1024/TM samples;
    the ~40 samples still buffered would take longer to drain: the trip is on the close)."""
    c = ctx.connect()
    mon = ctx.connect()
    dog, tm = arm_watchdog(ctx, c)
    contour_start(c, 4, b'CD 0,0,0,0')
    c.expect('DT 1', b':')
    on = [mon.mg('_MO' + ax) for ax in AXES]
    check(on == [0, 0, 0, 0], 'after SH ABCD MG _MOA.._MOD = %s, expected all 0' % on)
    sent, lowest = stream_zero_segments(c, 0.5, 20)
    if c.mg('kwdtrip') != 0:
        raise CaseFailure('the watchdog tripped while streaming (lowest level %d segments, '
                          'kwdtime %s)' % (lowest, c.ask('MG kwdtime')))
    t_last = c.mg('TIME')
    c.close(reset=True)
    end = time.monotonic() + 1.0
    while mon.mg('kwdtrip') != 1:
        if time.monotonic() > end:
            raise CaseFailure('kwdtrip still %s 1 s after the reset (TIME %s, last segment at '
                              '%d)' % (mon.ask('MG kwdtrip'), mon.ask('MG TIME'), t_last))
        time.sleep(0.005)
    kt = mon.mg('kwdtime')
    vals, bits = motors_off(ctx, mon)
    check(vals == [1, 1, 1, 1] and all(bits), 'after the trip MG _MOA.._MOD = %s, status bit 0 '
          '= %s' % (vals, bits))
    window = 10 * samples_per_ms(tm)
    check(t_last <= kt <= t_last + window, 'kwdtime %d, last segment at TIME %d: %+d samples, '
          'expected 0..%.2f (10 ms at TM %g)' % (kt, t_last, kt - t_last, window, tm))
    ctx.log('streamed %d segments (lowest level %d), kwdog %d, trip %+d samples after the last '
            'segment' % (sent, lowest, dog, kt - t_last))


@case(32, emulator_only=True)
def case_32_starvation(ctx):
    """Watchdog, starvation: as case 31 (with kwdog=40 set before XQ so that "after kwdog
    samples" is told apart from "at once") but the socket stays open and the stream simply
    stops; the buffer-empty instant is bracketed by polling `MG TIME;MG _CM;MG TIME`. Then
    kwdtrip = 1, motors off, and kwdtime - empty in [kwdog - 2, kwdog + 10 ms of samples]
    (2 samples = one segment of slack for whether a segment leaves the buffer at its start
    or its end)."""
    c = ctx.connect()
    mon = ctx.connect()
    dog, tm = arm_watchdog(ctx, c, kwdog=40)
    check(dog == 40, 'MG kwdog -> %s after kwdog=40' % dog)
    contour_start(c, 4, b'CD 0,0,0,0')
    c.expect('DT 1', b':')
    on = [mon.mg('_MO' + ax) for ax in AXES]
    check(on == [0, 0, 0, 0], 'after SH ABCD MG _MOA.._MOD = %s, expected all 0' % on)
    sent, lowest = stream_zero_segments(c, 0.5, 20)
    check(c.mg('kwdtrip') == 0, 'the watchdog tripped while streaming (lowest level %d)' % lowest)
    t_prev = None
    end = time.monotonic() + 2.0
    while True:
        units = c.transact('MG TIME;MG _CM;MG TIME')
        vals = [parse_number(u[:-3].decode('latin-1'), 'MG') for u in units]
        if int(vals[1]) == CM_EMPTY:
            t_empty_hi = vals[2]
            break
        t_prev = vals[0]
        check(time.monotonic() < end, 'buffer not empty 2 s after the stream stopped')
    check(t_prev is not None, 'the buffer was already empty when the stream stopped')
    end = time.monotonic() + 1.0
    while mon.mg('kwdtrip') != 1:
        if time.monotonic() > end:
            raise CaseFailure('kwdtrip still 0 1 s after the buffer ran empty (empty at TIME '
                              '%d..%d, now %s)' % (t_prev, t_empty_hi, mon.ask('MG TIME')))
        time.sleep(0.005)
    kt = mon.mg('kwdtime')
    vals, bits = motors_off(ctx, mon)
    check(vals == [1, 1, 1, 1] and all(bits), 'after the trip MG _MOA.._MOD = %s, status bit 0 '
          '= %s' % (vals, bits))
    lo = t_prev + dog - 2
    hi = t_empty_hi + dog + 10 * samples_per_ms(tm)
    check(lo <= kt <= hi, 'kwdtime %d; buffer empty between TIME %d and %d, kwdog %d: expected '
          '%.1f..%.1f' % (kt, t_prev, t_empty_hi, dog, lo, hi))
    ctx.log('buffer empty in (%d, %d], kwdtime %d = upper bound %+d samples (kwdog %d)'
            % (t_prev, t_empty_hi, kt, kt - t_empty_hi, dog))


@case(33)
def case_33_input_framing(ctx):
    """Beyond §6, the request side (§1.2): a command split across TCP segments (`SH ABCD` CR
    one byte at a time) -> ':'; three commands pipelined in one segment -> their three replies
    in order; CR LF as the terminator (LF tolerated) -> the same single reply, no extra unit."""
    c = ctx.connect()
    c.last_raw = bytearray()
    for b in b'SH ABCD\r':
        c.send_raw(bytes([b]))
        time.sleep(0.003)
    r = b''.join(c.read_units(1, what='reply to SH ABCD sent byte by byte'))
    check(r == b':', 'SH ABCD sent byte by byte -> %s' % show(r))
    c.last_raw = bytearray()
    c.send_raw(b'WH\rTPA\rSHA\r')
    units = c.read_units(3, what='replies to WH, TPA, SHA pipelined')
    match(r'IH[A-H]\r\n:', units[0], 'pipelined WH')
    match(INT + r'\r\n:', units[1], 'pipelined TPA')
    check(units[2] == b':', 'pipelined SHA -> %s' % show(units[2]))
    c.last_raw = bytearray()
    c.send_raw(b'TPA\r\n')
    match(INT + r'\r\n:', c.read_units(1, what='reply to TPA CR LF')[0], 'TPA CR LF')
    extra = c.quiet(0.05)
    check(not extra, 'after TPA CR LF, extra bytes %s (the LF taken for a command?)' % show(extra))
    match(r'IH[A-H]\r\n:', c.command('WH'), 'WH after TPA CR LF')


# ---------------------------------------------------------------------------------------
# Driver
# ---------------------------------------------------------------------------------------

FRAGMENT_SUBSET = sorted(n for n, c in CASES.items() if c.fragment_subset)


def run_with_emulator(args, case_obj, fragment=False):
    """Run one case against a fresh emulator; returns None or a failure message."""
    emu = None
    ctx = None
    msg = None
    try:
        emu = Emulator(args.emu, speed=case_obj.speed, fragment=fragment, verbose=args.verbose)
        ctx = Ctx(emu.host, emu.port, emu.port, True, float(case_obj.speed), args.verbose)
        try:
            case_obj.func(ctx)
        finally:
            ctx.close_all()
            if not emu.alive():
                raise CaseFailure('the emulator exited (code %s) during the case; stderr %s'
                                  % (emu.proc.returncode, show(emu.stderr_tail())))
    except CaseFailure as e:
        msg = str(e)
    except (OSError, struct.error, ValueError, IndexError) as e:
        msg = '%s: %s' % (type(e).__name__, e)
    except Exception:   # a bug of this client: still one line per case, and the traceback
        msg = 'client error: ' + traceback.format_exc().replace('\n', ' | ')
    finally:
        if emu is not None:
            bad_exit = emu.stop()
            if bad_exit and not msg:
                msg = bad_exit
    return msg, ctx.notes if ctx else []


def reset_between_cases(args):
    """With --connect the cases share one controller: abort motion (ends and flushes a contour
    left running or paused), resume DT 1, stop DR, clear the error latch."""
    try:
        c = Galil(args.host, args.port, 2.0)
        for line in ('AB 1', 'DT 1', 'DR 0', 'TC1'):
            c.transact(line)
        c.close()
    except (CaseFailure, OSError) as e:
        print('    reset between cases failed: %s' % e, flush=True)


def fragment_reads(args):
    """(reads for one QR, reads for one TP) from an emulator with --fragment-replies."""
    emu = None
    try:
        emu = Emulator(args.emu, speed=1, fragment=True)
        c = Galil(emu.host, emu.port)
        n0 = c.recv_calls
        c.qr()
        n1 = c.recv_calls
        c.command('TP')
        n2 = c.recv_calls
        c.close()
        return n1 - n0, n2 - n1
    except (CaseFailure, OSError) as e:
        return 'fragment check: %s' % e
    finally:
        if emu is not None:
            emu.stop()


def run_case(args, num):
    case_obj = CASES[num]
    if args.connect:
        if case_obj.emulator_only:
            return 'skipped', 'emulator-only (%s)' % case_obj.title, []
        ctx = Ctx(args.host, args.port, args.udp_port, False, 1.0, args.verbose)
        try:
            case_obj.func(ctx)
            return 'ok', None, ctx.notes
        except CaseSkipped as e:
            return 'skipped', str(e), ctx.notes
        except CaseFailure as e:
            return 'FAILED', str(e), ctx.notes
        except (OSError, struct.error, ValueError, IndexError) as e:
            return 'FAILED', '%s: %s' % (type(e).__name__, e), ctx.notes
        except Exception:
            trace = traceback.format_exc().replace('\n', ' | ')
            return 'FAILED', 'client error: ' + trace, ctx.notes
        finally:
            ctx.close_all()
            reset_between_cases(args)
    if num == 30:
        problems = selftest_framing()
        if problems:
            return 'FAILED', 'client self-test: %s' % '; '.join(problems), []
        failures = []
        notes = []
        for sub in FRAGMENT_SUBSET:
            msg, n = run_with_emulator(args, CASES[sub], fragment=True)
            if msg:
                failures.append('case %d: %s' % (sub, msg))
            if args.verbose:
                print('    fragment run: case %d %s' % (sub, 'FAILED' if msg else 'ok'))
        notes.append('fragment subset: cases %s' % ', '.join(map(str, FRAGMENT_SUBSET)))
        reads = fragment_reads(args)
        if isinstance(reads, str):
            failures.append(reads)
        else:
            notes.append('with --fragment-replies QR came in %d reads, TP in %d' % reads)
            if reads == (1, 1):
                failures.append('--fragment-replies did not fragment: QR and TP each came in '
                                'one read')
        if failures:
            return 'FAILED', 'with --fragment-replies: ' + ' | '.join(failures), notes
        return 'ok', None, notes
    msg, notes = run_with_emulator(args, case_obj)
    return ('FAILED', msg, notes) if msg else ('ok', None, notes)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split('\n\n')[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter,
                                epilog='cases:\n' + '\n'.join(
                                    '  %2d  %s' % (n, CASES[n].title) for n in sorted(CASES)))
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument('--emu', metavar='PATH', help='the galil-emu binary (started per case)')
    g.add_argument('--connect', metavar='HOST:PORT', help='an already running controller')
    p.add_argument('--udp-port', type=int, help='UDP port with --connect (default: the TCP port)')
    p.add_argument('--case', type=int, nargs='+', action='extend', metavar='N',
                   help='run only these cases (default: all)')
    p.add_argument('--verbose', '-v', action='store_true')
    args = p.parse_args(argv)
    if args.connect:
        host, _, port = args.connect.rpartition(':')
        args.host, args.port = host or '127.0.0.1', int(port)
        args.udp_port = args.udp_port or args.port
        print('against %s:%d (UDP %d): emulator-only cases are skipped'
              % (args.host, args.port, args.udp_port), flush=True)
    elif not os.access(args.emu, os.X_OK):
        print('galil-emu not executable: %s' % args.emu)
        return 2
    nums = sorted(set(args.case)) if args.case else sorted(CASES)
    unknown = [n for n in nums if n not in CASES]
    if unknown:
        p.error('unknown case(s) %s' % unknown)
    failed = 0
    t0 = time.monotonic()
    for n in nums:
        t = time.monotonic()
        try:
            status, msg, notes = run_case(args, n)
        except Exception:   # a bug of this client: still one line for the case
            status, msg, notes = 'FAILED', 'client error: ' + traceback.format_exc().replace(
                '\n', ' | '), []
        line = 'case %d %s' % (n, status)
        if msg:
            line += ': ' + msg
        if notes and status == 'ok':
            line += ' (note: %s)' % '; '.join(notes)
        if args.verbose:
            line += '  [%.2f s]' % (time.monotonic() - t)
        print(line, flush=True)
        if status == 'FAILED':
            failed += 1
    print('%d case(s), %d failed, %.1f s' % (len(nums), failed, time.monotonic() - t0), flush=True)
    return 1 if failed else 0


if __name__ == '__main__':
    sys.exit(main())
