// Placeholder translation unit until the journal lands (server/journal owner).
namespace sextant::server::journal {}
