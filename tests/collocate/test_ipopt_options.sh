#!/usr/bin/env bash
# Ipopt's option file is read only when the user names one (issue 18): a
# stray ./ipopt.opt in the working directory changes nothing; the same
# settings given with --ipopt-options (or ipopt-options in a problem file)
# do apply, and the report and the summary name the file and list them.
set -u
. "$(dirname "$0")/../cli/tap.sh"
exe=${SWINGOPT_EXE:?}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"

"$exe" collocate --plot none --out ref.mot --summary ref.json > ref.txt; ok $? "collocate in a clean directory"
it_ref=$(json ref.json iterations); obj_ref=$(json ref.json objective)
[ "$it_ref" -gt 1 ]; ok $? "the reference solve takes more than one iteration ($it_ref), so max_iter 1 would show"
[ "$(json ref.json ipopt_options_file)" = None ]; ok $? "summary: ipopt_options_file is null without --ipopt-options"

# a stray ipopt.opt that would change everything
printf 'max_iter 1\ntol 1e-2\n' > ipopt.opt
"$exe" collocate --plot none --out stray.mot --summary stray.json > stray.txt; ok $? "collocate with a stray ./ipopt.opt: exit 0"
[ "$(json stray.json iterations)" = "$it_ref" ] && [ "$(json stray.json objective)" = "$obj_ref" ]
ok $? "stray ./ipopt.opt ignored: same iterations ($(json stray.json iterations)) and objective"
cmp -s ref.mot stray.mot; ok $? "stray ./ipopt.opt ignored: the motion file is byte-identical"
! grep -q "option file" stray.txt; ok $? "stray ./ipopt.opt: Ipopt does not announce reading it"

# the same file named on purpose applies
mkdir sub && printf '# a comment line\nmax_iter 1   # stop after one\n' > sub/few.opt
"$exe" collocate --plot none --out few.mot --summary few.json --ipopt-options sub/few.opt > few.txt; r=$?
[ "$r" -eq 1 ]; ok $? "--ipopt-options with max_iter 1: not converged, exit 1 (got $r)"
[ "$(json few.json iterations)" = 1 ]; ok $? "--ipopt-options applied: 1 iteration"
[ "$(json few.json ipopt_options_file)" = sub/few.opt ]; ok $? "summary names the options file"
[ "$(json few.json ipopt_options.max_iter)" = 1 ]; ok $? "summary lists max_iter 1 from it"
grep -q "Ipopt options file sub/few.opt: max_iter 1" few.txt; ok $? "the report names the file and what it set"

# the same through a problem file
cat > p.ini <<'INI'
[problem]
task = collocate

[collocate]
ipopt-options = sub/few.opt
plot = none
out = pf.mot
summary = pf.json
INI
"$exe" run p.ini > pf.txt 2>&1; r=$?
[ "$(json pf.json iterations 2>/dev/null)" = 1 ]; ok $? "problem file key ipopt-options applies (exit $r, 1 iteration)"

# bad files: named, with the line, exit 2, nothing written
printf 'max_iter\n' > nov.opt
"$exe" collocate --plot none --out bad.mot --ipopt-options nov.opt 2> err.txt; r=$?
[ $r -eq 2 ] && grep -q "nov.opt:1: option 'max_iter' has no value" err.txt && [ ! -e bad.mot ]
ok $? "an option without a value: exit 2, file:line, nothing written"
printf 'no_such_ipopt_option 3\n' > unk.opt
"$exe" collocate --plot none --out bad.mot --ipopt-options unk.opt > out.txt 2> err.txt; r=$?
[ $r -eq 2 ] && grep -q "unk.opt: Ipopt rejected an option" err.txt && [ ! -e bad.mot ]
ok $? "an option Ipopt does not know: exit 2 naming the file, nothing written"
"$exe" collocate --plot none --out bad.mot --ipopt-options missing.opt 2> err.txt; r=$?
[ $r -eq 2 ] && grep -q "missing.opt: cannot open" err.txt; ok $? "a missing options file: exit 2"
done_testing
