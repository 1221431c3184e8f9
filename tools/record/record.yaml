# flydar-record configuration (every key optional; flags override them).
compression: zstd        # zstd | none
zstd_level: 3            # 1 (fast) .. 19 (small)
chunk_size_kib: 1024     # a chunk is written once it holds this much (uncompressed)
flush_interval_s: 1.0    # ...or once its first message is this old: a crash loses at most this
queue_limit_mib: 64      # samples waiting for the disk beyond this are dropped (and counted)
fsync: true              # fsync every chunk: survives a power loss, not only a crash
