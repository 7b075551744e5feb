// A plugin for plugin_test: one exported entry, and a function of the same name as one in the
// test program, hidden, to show that the two never mix.
extern "C" SP_PLUGIN_EXPORT int sp_fixture_entry() { return 42; }

// A table whose size field does not match the layout plugin_test expects (PluginTable refuses it).
struct FixtureTable {
  unsigned long size;
};
extern "C" SP_PLUGIN_EXPORT const FixtureTable* sp_fixture_table() {
  static const FixtureTable table = {1};
  return &table;
}
