"""Reports built from a store's files only: tables (Markdown, CSV) and figures (PNG);
:func:`.build.build` is the entry point."""
