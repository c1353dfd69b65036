(batch* "../../../../examples/hello.clp")
