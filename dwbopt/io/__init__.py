"""Every file format: safe YAML, schema helpers, layout/problem/study files, CSV tables and
result folders written whole or not at all."""
