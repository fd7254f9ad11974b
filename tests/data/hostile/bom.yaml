name: bom
