# ports/: platform code (POSIX files, RINEX, outputs, the host CLI). May allocate.
