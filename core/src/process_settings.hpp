#pragma once
// Private: the one place where pare_core touches process-wide settings (style.md rule 8).

namespace pare::detail {

/// PCL reports recoverable conditions (e.g. "not enough correspondences") on stderr; core never
/// prints, and those conditions come back as result statuses instead. Idempotent, thread-safe.
void silencePclConsole();

}  // namespace pare::detail
