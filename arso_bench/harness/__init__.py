"""The harness: plan of run specs (:mod:`.plan`) -> executor (:mod:`.executors`) -> one record
per run (:mod:`.record`) -> store (:mod:`.store`), driven by :func:`.sweep.sweep`."""
