#!/usr/bin/env python3
"""docs_check.py UAVM SOURCE_DIR missions|repl — the docs' examples, flown as written.

missions: the mission of docs/first-mission.md and the first example of docs/lua-api.md
          (their first ```lua blocks), each flown in the MBZIRC building: success, one
          passage in, no collision.
repl:     the session after <!-- walkthrough --> in docs/repl.md, replayed against the
          command line it starts with: each `uavm> ` line is sent, the lines under it are
          the output expected (numbers may differ, `...` stands for anything);
          `-- wait until ctx.t > N` polls ctx.t, `-- wait until the flight ends` waits
          for the engine to stop; the lines after that are looked for in the rest of
          the output, in order.
"""
import json
import os
import re
import subprocess
import sys
import tempfile
import time

uavm, src, what = sys.argv[1], sys.argv[2], sys.argv[3]


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def first_lua_block(path, after=""):
    text = open(path).read()
    text = text[text.index(after):] if after else text
    m = re.search(r"```lua\n(.*?)```", text, re.S)
    if not m:
        fail(path + ": no ```lua block")
    return m.group(1)


def fly(code, name):
    with tempfile.TemporaryDirectory() as d:
        f = os.path.join(d, name)
        open(f, "w").write(code)
        p = subprocess.run([uavm, "sim", f, "--world", os.path.join(src, "examples/worlds/mbzirc_building.lua")],
                           capture_output=True, text=True, timeout=300)
        last = p.stdout.strip().splitlines()[-1] if p.stdout.strip() else ""
        try:
            s = json.loads(last)
        except ValueError:
            fail(name + ": no summary line: " + p.stderr[-400:])
        if not s["success"] or s["collisions"] != 0:
            fail(name + ": " + s["message"])
        if [x["direction"] for x in s["passages"]] != ["in"]:
            fail(name + ": passages " + str(s["passages"]))
        print(name + ": " + s["message"] + " after %.1f s" % s["sim_time_s"])


NUMBER = r"-?\d+(?:\.\d+)?(?:e[-+]?\d+)?"


def pattern(expected):
    out = ""
    for part in re.split(r"(\.\.\.|-?\d+(?:\.\d+)?)", expected):
        if part == "...":
            out += ".*"
        elif re.fullmatch(r"-?\d+(?:\.\d+)?", part or "x"):
            out += NUMBER
        else:
            out += re.escape(part)
    return re.compile(out + r"\Z")


def repl():
    text = open(os.path.join(src, "docs/repl.md")).read()
    block = re.search(r"<!-- walkthrough -->\n```\n(.*?)```", text, re.S).group(1).splitlines()
    command = block[0]
    if not command.startswith("$ build/bin/uavm "):
        fail("the walkthrough does not start with the command: " + command)
    args = [uavm] + command[len("$ build/bin/uavm "):].split()
    args = [os.path.join(src, a) if a.startswith("examples/") else a for a in args]
    p = subprocess.Popen(args, stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         bufsize=1, cwd=src)
    steps = []  # (input, [expected lines])
    for line in block[1:]:
        if line.startswith("uavm> "):
            steps.append((line[len("uavm> "):], []))
        else:
            steps[-1][1].append(line)
    deadline = time.time() + 200

    def send(chunk):
        p.stdin.write(chunk + "\n")
        p.stdin.flush()

    def read():
        if time.time() > deadline:
            fail("the walkthrough took too long")
        return p.stdout.readline()

    for chunk, expected in steps:
        m = re.match(r"-- wait until ctx\.t > (\d+)", chunk)
        if m:
            while True:
                send("ctx.t")
                t = read()
                if not t:
                    fail("the engine stopped while waiting for ctx.t > " + m.group(1))
                if float(t) > float(m.group(1)):
                    break
                time.sleep(0.2)
            continue
        if chunk.startswith("-- wait until the flight ends"):
            rest = []
            while True:
                try:
                    send("ctx.t")
                except BrokenPipeError:
                    break
                line = read()
                if not line:
                    break
                if not re.fullmatch(NUMBER, line.strip()):
                    rest.append(line.rstrip("\n"))
                time.sleep(0.2)
            try:
                p.stdin.close()
            except BrokenPipeError:
                pass
            rest += p.stdout.read().splitlines()
            p.wait(timeout=60)
            at = 0
            for e in expected:
                pat = pattern(e)
                while at < len(rest) and not pat.match(rest[at]):
                    at += 1
                if at == len(rest):
                    fail("after the flight: no line like " + repr(e) + " in " + repr(rest))
                at += 1
            print("repl walkthrough ok: " + " | ".join(rest[:2]))
            return
        send(chunk)
        for e in expected:
            got = read().rstrip("\n")
            if not pattern(e).match(got):
                fail("%s: expected %r, got %r" % (chunk, e, got))
        print("ok: " + chunk)
    fail("the walkthrough does not end with the flight")


if what == "missions":
    fly(first_lua_block(os.path.join(src, "docs/first-mission.md")), "first_mission.lua")
    fly(first_lua_block(os.path.join(src, "docs/lua-api.md"), "## A mission"), "lua_api_example.lua")
    print("docs missions ok")
elif what == "repl":
    repl()
else:
    fail("missions or repl")
