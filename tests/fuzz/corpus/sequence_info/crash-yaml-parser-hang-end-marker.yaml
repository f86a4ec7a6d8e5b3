%YAML:1.0
format_version: 1
...
-x
-