//! Import of user data (filled in by the import work).
