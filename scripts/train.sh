#!/usr/bin/env bash
echo "train: the distributed training graph is not built yet (issue 5)" >&2
exit 2
