#include <photon/detail/number_format.hpp>
int main() {}
