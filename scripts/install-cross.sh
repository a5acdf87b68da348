#!/usr/bin/env bash
# The former name of scripts/install-tools.sh, kept while README.md still names it.
exec bash "$(dirname "$0")/install-tools.sh" "$@"
