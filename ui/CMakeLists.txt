# SPDX-License-Identifier: MIT
# Filled in by the workbench issue.
