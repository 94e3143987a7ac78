// An empty program that links one layer's archive whole (lib/CMakeLists.txt, wip_<layer>_links):
// it builds only if every object of the layer finds what it calls in the layers and libraries that
// layer links, so a call the wrong way through the layers is an undefined reference.
int main() { return 0; }
