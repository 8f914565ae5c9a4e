#!/bin/sh
# Stands in for a deployment check whose prerequisite is not in this tree yet: ctest shows it
# as skipped (exit 77) with the reason.
echo "SKIP: $*"
exit 77
