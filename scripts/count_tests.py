"""Count the TAP results of every test program in meson's testlog.json files
(one per build: the plain and the sanitizer build) and print the closing line
"N passed, N failed, N skipped" summed over them.  A test program that failed
without a TAP failure line (crash, timeout) counts as one failure.  The
pytest suite of the Python module (meson test "pytest") prints one TAP line
per pytest test (python/tests/conftest.py), so its tests count one by one."""
import json
import re
import sys

passed = failed = skipped = 0
bad_programs = []
for logfile in sys.argv[1:]:
    build = logfile.split("/meson-logs/")[0]
    with open(logfile) as f:
        for line in f:
            if not line.strip():
                continue
            rec = json.loads(line)
            out = rec.get("stdout") or ""
            p = f_ = s = 0
            for tline in out.splitlines():
                if re.match(r"^ok \d+.*# SKIP", tline, re.I):
                    s += 1
                elif re.match(r"^ok \d+", tline):
                    p += 1
                elif re.match(r"^not ok \d+", tline):
                    f_ += 1
            if rec.get("result") not in ("OK", "EXPECTEDFAIL", "SKIP") and f_ == 0:
                f_ = 1
            if f_:
                bad_programs.append(build + ":" + str(rec.get("name")))
            passed += p
            failed += f_
            skipped += s
if bad_programs:
    print("failing test programs: " + ", ".join(bad_programs))
print(f"{passed} passed, {failed} failed, {skipped} skipped")
sys.exit(1 if failed else 0)
