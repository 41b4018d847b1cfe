// Clip geometry into the depth buffer only (colour writes are masked by the caller).
void main() {}
