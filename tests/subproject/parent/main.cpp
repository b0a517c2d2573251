// A parent project's program linking vismo::vismo; the subproject tests only configure it.
#include <vismo/vismo.hpp>

int main() { return vismo::Scene{}.width > 0 ? 0 : 1; }
