# Setup shared by the opensim suite's scripts (sourced): TAP helpers, the
# executable, the shipped trial and subject01.osim, a scratch directory.
set -u
. "${SWINGOPT_SOURCE_ROOT:?}/tests/cli/tap.sh"
exe=${SWINGOPT_EXE:?}
here=$SWINGOPT_SOURCE_ROOT/tests/opensim
data=${SWINGOPT_SHARED_DATA:?}/opensim-gait10dof
osim=$data/subject01.osim
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
