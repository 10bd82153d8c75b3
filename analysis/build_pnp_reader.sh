#!/bin/sh
# Build analysis/pnp_read.cpp against Petri Net Plans' own C++ library (its PNML loader).
#
#   analysis/build_pnp_reader.sh PNP_CHECKOUT OUT_DIR
#
# PNP_CHECKOUT is a checkout of https://github.com/iocchi/PetriNetPlans (the PNP/ folder is
# used; it is copied into OUT_DIR, never changed). Needs g++ (C++11), flex and libxml2's
# headers (Debian: g++ flex libxml2-dev). PNP's CMake build also wants Boost for its
# learning_plan part, which the loader does not use, so this compiles the library's sources
# (the pnp_SRC list of PNP/src/CMakeLists.txt) directly. Prints the reader's path; then
#   PETRI_IMITATION_PNP_READER=OUT_DIR/pnp_read python -m pytest tests/planning/test_pnp_reader.py
set -eu
[ $# -eq 2 ] || { echo "usage: $0 PNP_CHECKOUT OUT_DIR" >&2; exit 2; }
here=$(cd "$(dirname "$0")" && pwd)
[ -f "$1/PNP/src/basic_plan/xml_plan_instantiator.cpp" ] || { echo "$1: not a PetriNetPlans checkout (no PNP/src)" >&2; exit 1; }
mkdir -p "$2"
out=$(cd "$2" && pwd)
rm -rf "$out/PNP" && cp -r "$1/PNP" "$out/PNP"
cd "$out/PNP/src/parser" && flex ConditionScanner.yy   # writes ConditionScanner.cpp, as PNP's CMake does
cd "$out/PNP/src"
objects=""
for src in conditionchecker.cpp petrinet.cpp pnp_action.cpp pnp_action_loader_txt.cpp pnp_executable.cpp \
           pnp_executer.cpp pnp_instantiators.cpp pnp_plan.cpp utils.cpp basic_plan/xml_plan_instantiator.cpp \
           parser/ConditionParser.cpp parser/ConditionScanner.cpp connection_observer.cpp; do
  obj="$out/$(basename "$src" .cpp).o"
  g++ -std=c++11 -O1 -w -I../include -I../include/pnp -I/usr/include/libxml2 -c "$src" -o "$obj"
  objects="$objects $obj"
done
g++ -std=c++11 -O1 -Wall -Wextra -isystem ../include -isystem /usr/include/libxml2 "$here/pnp_read.cpp" $objects -lxml2 -o "$out/pnp_read"
echo "$out/pnp_read"
